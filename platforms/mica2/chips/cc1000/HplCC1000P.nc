#include "hardware.h"
#include "CC1000Const.h"

/* The CC1000's configuration bus on the Mica2, bit-banged on port D: PALE
 * (PD4) low frames the address, PCLK (PD6) clocks each bit, PDATA (PD7)
 * carries it both ways. CHP_OUT (PA6) is the lock line. Init, run at platform
 * init, leaves the bus idle (all high) and the chip fully powered down. */
module HplCC1000P @safe() {
  provides interface Init as PlatformInit;
  provides interface HplCC1000;
}
implementation {
  enum {
    PALE = 4,      /* PD4 */
    PCLK = 6,      /* PD6 */
    PDATA = 7,     /* PD7 */
    CHP_OUT = 6,   /* PA6 */
  };

  /* Eight bits MSB first, each on PDATA across a PCLK pulse. One
   * instruction is 136 ns, longer than any of the bus's setup and hold
   * times, so no delays are needed. */
  void shiftOut(uint8_t b) {
    uint8_t i;
    for (i = 0; i < 8; i++) {
      if (b & 0x80)
        PORTD |= _BV(PDATA);
      else
        PORTD &= ~_BV(PDATA);
      PORTD &= ~_BV(PCLK);
      PORTD |= _BV(PCLK);
      b <<= 1;
    }
  }

  /* The address phase: 7 address bits and the write flag, PALE low. */
  void address(uint8_t addr, bool write) {
    PORTD &= ~_BV(PALE);
    shiftOut((uint8_t)(addr << 1) | (write ? 1 : 0));
  }

  async command void HplCC1000.write(uint8_t addr, uint8_t data) {
    atomic {
      address(addr, TRUE);
      PORTD |= _BV(PALE);
      shiftOut(data);
      PORTD |= _BV(PDATA);
    }
  }

  /* The chip drives PDATA with each data bit while PCLK is low. */
  async command uint8_t HplCC1000.read(uint8_t addr) {
    uint8_t i, data = 0;
    atomic {
      address(addr, FALSE);
      DDRD &= ~_BV(PDATA);
      PORTD &= ~_BV(PDATA);
      PORTD |= _BV(PALE);
      for (i = 0; i < 8; i++) {
        PORTD &= ~_BV(PCLK);
        asm volatile("nop");
        data = (uint8_t)(data << 1) | ((PIND >> PDATA) & 1);
        PORTD |= _BV(PCLK);
      }
      PORTD |= _BV(PDATA);
      DDRD |= _BV(PDATA);
    }
    return data;
  }

  async command bool HplCC1000.getLOCK() {
    return (PINA >> CHP_OUT) & 1;
  }

  command error_t PlatformInit.init() {
    atomic {
      PORTD |= _BV(PALE) | _BV(PCLK) | _BV(PDATA);
      DDRD |= _BV(PALE) | _BV(PCLK) | _BV(PDATA);
      DDRA &= ~_BV(CHP_OUT);
      PORTA &= ~_BV(CHP_OUT);
    }
    call HplCC1000.write(CC1K_MAIN, CC1K_MAIN_POWER_DOWN);
    call HplCC1000.write(CC1K_PA_POW, 0x00);
    return SUCCESS;
  }
}
