#include "hardware.h"

/* Puts the ATmega128 to sleep when the task queue is empty (TEP 112), in the
 * deepest mode that keeps every enabled wake-up source working:
 *  - IDLE while anything clocked from the CPU clock may interrupt: a UART
 *    or SPI enabled (the radio listening), TWI, Timer1/2/3 interrupts;
 *  - ADC noise reduction while the ADC is on;
 *  - POWER_SAVE while Timer0, running from the 32 kHz crystal, is the only
 *    wake-up source; EXT_STANDBY instead when its next compare is close,
 *    because waking from power-save restarts the main oscillator, which
 *    takes about as long as EXT_STANDBY_T0_THRESHOLD Timer0 ticks;
 *  - POWER_DOWN with no timer at all (only external interrupts wake it).
 * The mode is worked out from the registers at each sleep, so McuPowerState
 * has nothing to record. SchedulerBasicP calls sleep() with interrupts off,
 * and it returns with them off again. McuActivity hears of every sleep
 * (ActivityTimeC's meter of active time; nothing when it is not wired): as
 * the sleep begins, just before and just after the sleep instruction. */
module McuSleepC @safe() {
  provides interface McuSleep;
  provides interface McuPowerState;
  uses interface McuActivity;
}
implementation {
  enum {
    /* MCUCR's SM2..SM0 (bits 2, 4, 3) for each mode. */
    SLEEP_MASK = _BV(SM2) | _BV(SM1) | _BV(SM0),
    MODE_IDLE = 0,
    MODE_ADC_NR = _BV(SM0),
    MODE_POWER_DOWN = _BV(SM1),
    MODE_POWER_SAVE = _BV(SM1) | _BV(SM0),
    MODE_EXT_STANDBY = _BV(SM2) | _BV(SM1) | _BV(SM0),

    EXT_STANDBY_T0_THRESHOLD = 12,
    TIMER0_INTERRUPTS = _BV(OCIE0) | _BV(TOIE0),
  };

  uint8_t sleepMode() {
    if ((UCSR0B & (_BV(RXEN0) | _BV(TXEN0))) || (UCSR1B & (_BV(RXEN1) | _BV(TXEN1)))
        || (SPCR & _BV(SPE)) || (TWCR & _BV(TWEN))
        || (TIMSK & ~TIMER0_INTERRUPTS) || ETIMSK)
      return MODE_IDLE;
    if (ADCSRA & _BV(ADEN))
      return MODE_ADC_NR;
    if ((ASSR & _BV(AS0)) && (TIMSK & TIMER0_INTERRUPTS)) {
      if ((uint8_t)(OCR0 - TCNT0) < EXT_STANDBY_T0_THRESHOLD)
        return MODE_EXT_STANDBY;
      return MODE_POWER_SAVE;
    }
    return MODE_POWER_DOWN;
  }

  async command void McuSleep.sleep() {
    uint8_t mode;

    call McuActivity.goingToSleep();
    mode = sleepMode();

    /* Sleeping while a Timer0 register write is still crossing into the
     * 32 kHz domain can lose the write or the wake-up; wait for it. */
    if (ASSR & _BV(AS0))
      atm128_wait_timer0_async();
    MCUCR = (MCUCR & ~SLEEP_MASK) | mode | _BV(SE);
    call McuActivity.sleeping();
    /* The instruction after sei always runs before an interrupt, so an
     * interrupt that is already pending wakes the sleep at once instead of
     * slipping in between. The nop is for simavr 1.6, which takes a pending
     * interrupt only two instructions after sei: without it, sleep would
     * return at once and cli close the window again, for ever. On the mote
     * it costs one cycle. */
    asm volatile("sei\n\tsleep\n\tnop\n\tcli" : : : "memory");
    call McuActivity.woken();
    MCUCR &= ~_BV(SE);
  }

  async command void McuPowerState.update() { }

  default async command void McuActivity.goingToSleep() { }
  default async command void McuActivity.sleeping() { }
  default async command void McuActivity.woken() { }
}
