#include "hardware.h"

/* Puts the Mica2's pins and clocks in a known, low-power state before any
 * driver starts, then runs the LEDs' init. Pins and values are those TinyOS 2
 * uses on the mica2 (see the pin map in the platform notes); the radio's own
 * pins are set by its HPL components. */
module PlatformP @safe() {
  provides interface Init;
  uses interface Init as LedsInit;
  uses interface Init as RadioInit;
}
implementation {
  enum {
    FLASH_CS = 3,     /* PA3, active low */
    SERIAL_ID = 4,    /* PA4, DS2401 one-wire: input, no pull-up */
  };

  command error_t Init.init() {
    atomic {
      /* The 32.768 kHz oscillator takes long to settle, so start it first:
       * Timer0 interrupts off, then Timer0 clocked from TOSC1/TOSC2.
       * HilTimerMilliC programs the timer itself at software init. */
      TIMSK &= ~(_BV(OCIE0) | _BV(TOIE0));
      ASSR |= _BV(AS0);

      /* Sensor-board power lines PW0..PW7 driven low: boards unpowered. */
      PORTC = 0x00;
      DDRC = 0xff;

      /* Serial-ID line floating for its one-wire driver; external flash
       * deselected, so it ignores the SPI-like lines it shares. */
      DDRA &= ~_BV(SERIAL_ID);
      PORTA &= ~_BV(SERIAL_ID);
      PORTA |= _BV(FLASH_CS);
      DDRA |= _BV(FLASH_CS);
    }
    /* The radio's pins: its configuration bus idle, the chip powered down
     * until a radio driver starts it, its SPI port off. */
    call RadioInit.init();
    return call LedsInit.init();
  }

  default command error_t LedsInit.init() { return SUCCESS; }
  default command error_t RadioInit.init() { return SUCCESS; }
}
