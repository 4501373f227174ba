#include "hardware.h"

/* The CC1000's RSSI output on ADC0, referenced to AREF (the supply on a
 * Mica2): a higher reading is a weaker signal. One conversion at a time for
 * the radio's clients; cancel() drops the result of a conversion under way.
 * The ADC stays enabled from the first reading until off(): a conversion
 * then takes 13 ADC clocks (113 us) instead of the 25 of a cold start, which
 * narrows the window in which two motes' clear-channel readings miss each
 * other's carrier. The radio calls off() when it stops listening, since an
 * enabled ADC keeps the MCU out of its deeper sleep modes. A conversion
 * ends while the MCU sleeps between radio bytes, and the interrupt, which
 * runs the clear-channel logic, tells McuActivity first thing (as
 * HplCC1000SpiP's does). */
module HplCC1000RssiP @safe() {
  provides interface ReadNow<uint16_t> as Rssi[uint8_t client];
  provides async command void cancel();
  provides async command void off();
  uses interface McuActivity;
}
implementation {
  enum {
    /* ADC clock 7.3728 MHz / 64 = 115 kHz, within the 50-200 kHz the
     * ADC needs for full resolution; a conversion from cold takes 25 ADC
     * clocks, 217 us. */
    ADC_ON = _BV(ADEN) | _BV(ADPS2) | _BV(ADPS1),
    ADC_START = ADC_ON | _BV(ADSC) | _BV(ADIE),
  };

  uint8_t current;   /* the client + 1 while a conversion runs, else 0 */

  async command error_t Rssi.read[uint8_t client]() {
    atomic {
      if (current)
        return EBUSY;
      current = client + 1;
      ADMUX = 0;             /* REFS = AREF, right-adjusted, channel 0 */
      /* Writing ADIF clears a flag left by a conversion whose interrupt
       * off() cut short, so the reading is this conversion's. */
      ADCSRA = ADC_START | _BV(ADIF);
    }
    return SUCCESS;
  }

  async command void cancel() {
    atomic current = 0;
  }

  async command void off() {
    atomic {
      current = 0;
      ADCSRA = _BV(ADIF);
    }
  }

  ATM128_ISR(ADC_vect) {
    uint8_t client;
    uint16_t value;
    call McuActivity.woken();
    client = current;
    value = ADCL;
    value |= (uint16_t)ADCH << 8;
    ADCSRA = ADC_ON;
    current = 0;
    if (client)
      signal Rssi.readDone[client - 1](SUCCESS, value);
  }

  default async event void Rssi.readDone[uint8_t client](error_t result, uint16_t val) { }
  default async command void McuActivity.woken() { }
}
