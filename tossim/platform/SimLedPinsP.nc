#include "sim_energy.h"

/* Three active-low output pins, as on a Mica2 (PA2, PA1, PA0). A LED is lit
 * while its pin is an output driven low; the energy ledger is told at once. */
module SimLedPinsP @safe() {
  provides interface GeneralIO as Pin[uint8_t pin];
}
implementation {
  /* norace: the simulator runs one event at a time. */
  norace uint8_t level;    /* bit set: pin high */
  norace uint8_t output;   /* bit set: pin is an output */
  norace uint8_t lit;      /* the LEDs the ledger was last told were on */

  void changed() {
    uint8_t now = output & ~level & 7;
    if (now != lit) {
      lit = now;
      sim_energy_leds(TOS_NODE_ID, now);
    }
  }

  async command void Pin.set[uint8_t pin]() { level |= 1 << pin; changed(); }
  async command void Pin.clr[uint8_t pin]() { level &= ~(1 << pin); changed(); }
  async command void Pin.toggle[uint8_t pin]() { level ^= 1 << pin; changed(); }
  async command bool Pin.get[uint8_t pin]() { return (level >> pin) & 1; }
  async command void Pin.makeInput[uint8_t pin]() { output &= ~(1 << pin); changed(); }
  async command bool Pin.isInput[uint8_t pin]() { return !((output >> pin) & 1); }
  async command void Pin.makeOutput[uint8_t pin]() { output |= 1 << pin; changed(); }
  async command bool Pin.isOutput[uint8_t pin]() { return (output >> pin) & 1; }
}
