#include "hardware.h"

/* Puts the Mica2's pins and clocks in a known, low-power state before any
 * driver starts, then runs the LEDs' init. Pins and values are those TinyOS 2
 * uses on the mica2 (see the pin map in the platform notes). */
module PlatformP @safe() {
  provides interface Init;
  uses interface Init as LedsInit;
}
implementation {
  /* CC1000 configuration interface: bit-banged on port D, plus a status
   * line on port A. */
  enum {
    CC_PALE = 4,      /* PD4 */
    CC_PCLK = 6,      /* PD6 */
    CC_PDATA = 7,     /* PD7 */
    CC_CHP_OUT = 6,   /* PA6, input */
    FLASH_CS = 3,     /* PA3, active low */
    SERIAL_ID = 4,    /* PA4, DS2401 one-wire: input, no pull-up */
    SPI_SS = 0,       /* PB0 */
    SPI_SCK = 1,      /* PB1, clocked by the CC1000's DCLK */
    SPI_MOSI = 2,     /* PB2 */
    SPI_MISO = 3,     /* PB3 */

    CC1K_MAIN = 0x00,
    CC1K_PA_POW = 0x0B,
    /* RX_PD | TX_PD | FS_PD | CORE_PD | BIAS_PD | RESET_N: everything off,
     * out of reset. */
    CC1K_MAIN_POWER_DOWN = 0x3F,
  };

  /* Clocks out the 8 bits of b, MSB first: data on PDATA, then a PCLK
   * pulse low and back high. One instruction is 136 ns, longer than any
   * of the CC1000's configuration-bus timings. */
  void cc1kShift(uint8_t b) {
    uint8_t i;
    for (i = 0; i < 8; i++) {
      if (b & 0x80)
        PORTD |= _BV(CC_PDATA);
      else
        PORTD &= ~_BV(CC_PDATA);
      PORTD &= ~_BV(CC_PCLK);
      PORTD |= _BV(CC_PCLK);
      b <<= 1;
    }
  }

  /* A configuration write: with PALE low, 7 address bits and a 1 (write);
   * with PALE high, the 8 data bits. The bus is left idle (all high). */
  void cc1kWrite(uint8_t addr, uint8_t value) {
    PORTD &= ~_BV(CC_PALE);
    cc1kShift((uint8_t)(addr << 1) | 1);
    PORTD |= _BV(CC_PALE);
    cc1kShift(value);
    PORTD |= _BV(CC_PDATA);
  }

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

      /* Radio SPI off: /SS an output driven low, the data and clock lines
       * inputs, as TinyOS leaves them while the radio does not listen. */
      PORTB &= ~(_BV(SPI_SS) | _BV(SPI_SCK) | _BV(SPI_MOSI) | _BV(SPI_MISO));
      DDRB = (DDRB & ~(_BV(SPI_SCK) | _BV(SPI_MOSI) | _BV(SPI_MISO))) | _BV(SPI_SS);

      /* CC1000 bus idle high, lock line an input, and the chip fully
       * powered down with its amplifier off until a radio driver starts it. */
      PORTD |= _BV(CC_PALE) | _BV(CC_PCLK) | _BV(CC_PDATA);
      DDRD |= _BV(CC_PALE) | _BV(CC_PCLK) | _BV(CC_PDATA);
      DDRA &= ~_BV(CC_CHP_OUT);
      PORTA &= ~_BV(CC_CHP_OUT);
      cc1kWrite(CC1K_MAIN, CC1K_MAIN_POWER_DOWN);
      cc1kWrite(CC1K_PA_POW, 0x00);
    }
    return call LedsInit.init();
  }

  default command error_t LedsInit.init() { return SUCCESS; }
}
