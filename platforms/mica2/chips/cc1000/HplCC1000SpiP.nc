#include "hardware.h"

/* The CC1000's data path on the Mica2: the radio's DCLK drives SCK (PB1) of
 * the SPI port, which runs as a slave in mode 0; data in on MOSI (PB2) and
 * out on MISO (PB3). /SS (PB0) is released while the port is on and driven
 * low while it is off. The port is switched off altogether when the radio
 * does not listen, so that the MCU may sleep deeper than IDLE.
 *
 * While the radio listens or sends, this interrupt wakes the MCU from IDLE
 * once a radio byte, and most of the MCU's active time is spent in it: it
 * tells McuActivity (the Mica2's ActivityTimeC, when wired) first thing, so
 * that the meter counts it as active time. */
module HplCC1000SpiP @safe() {
  provides interface Init as PlatformInit;
  provides interface HplCC1000Spi;
  uses interface McuActivity;
}
implementation {
  enum {
    SS = 0, SCK = 1, MOSI = 2, MISO = 3,
  };

  command error_t PlatformInit.init() {
    atomic {
      SPCR = 0;
      DDRB = (DDRB & ~(_BV(SCK) | _BV(MOSI) | _BV(MISO))) | _BV(SS);
      PORTB &= ~(_BV(SS) | _BV(SCK) | _BV(MOSI) | _BV(MISO));
    }
    return SUCCESS;
  }

  /* Reading SPDR after SPSR clears SPIF, and the data is the radio's. */
  ATM128_ISR(SPI_STC_vect) {
    uint8_t data;
    call McuActivity.woken();
    (void)SPSR;
    data = SPDR;
    signal HplCC1000Spi.dataReady(data);
  }

  async command void HplCC1000Spi.writeByte(uint8_t data) {
    SPDR = data;
  }

  async command void HplCC1000Spi.txMode() {
    atomic DDRB |= _BV(MISO) | _BV(MOSI);
  }

  async command void HplCC1000Spi.rxMode() {
    atomic DDRB &= ~(_BV(MISO) | _BV(MOSI));
  }

  async command void HplCC1000Spi.enableIntr() {
    atomic {
      DDRB &= ~_BV(SS);
      SPCR = _BV(SPIE) | _BV(SPE);
    }
  }

  async command void HplCC1000Spi.disableIntr() {
    atomic {
      SPCR = 0;
      PORTB &= ~_BV(SS);
      DDRB |= _BV(SS);
    }
  }

  default async event void HplCC1000Spi.dataReady(uint8_t data) { }
  default async command void McuActivity.woken() { }
}
