#include "Timer.h"
#include "hardware.h"

/* The 32-bit millisecond Counter and its one Alarm, on Timer0 clocked
 * asynchronously from the 32.768 kHz crystal, divided by 32: one tick is a
 * binary millisecond (1/1024 s, 7200 CPU cycles). Timer0 runs in CTC mode:
 * it counts 0..OCR0, raises the compare interrupt as it restarts from 0,
 * and the interrupt adds the period that ended (OCR0 + 1 ticks) to `base`,
 * so the time is base + TCNT0.
 *
 * OCR0 is reprogrammed for every alarm, so the compare comes exactly when
 * the alarm is due, and is at most MAXT ticks away when no alarm is near,
 * which keeps the 8-bit count well clear of wrapping. A new OCR0 is always
 * at least MINDT ticks ahead of TCNT0: a write to OCR0 takes a couple of
 * 32 kHz cycles to reach the timer, and a compare value the counter has
 * already passed would only match after a full 256-tick lap. */
module AlarmCounterMilliP @safe() {
  provides interface Init;
  provides interface Alarm<TMilli, uint32_t>;
  provides interface Counter<TMilli, uint32_t>;
}
implementation {
  enum {
    MINDT = 2,
    MAXT = 230,
    /* CTC (WGM01), clock = TOSC / 32 (CS02..0 = 011). */
    TCCR0_SETTING = _BV(WGM01) | _BV(CS01) | _BV(CS00),
    /* About one 32 kHz period of busy waiting, 4 CPU cycles per loop. */
    ONE_TOSC_LOOPS = (MICA2_CPU_HZ / MICA2_32KHZ_HZ + 3) / 4 + 1,
  };

  uint32_t base;       /* the time at which TCNT0 last restarted from 0 */
  uint8_t top;         /* OCR0: the current period is top + 1 ticks */
  bool armed;
  uint32_t alarmT0;
  uint32_t alarmDt;

  /* The time, with interrupts off. A compare whose interrupt has not run
   * yet has restarted TCNT0 but not yet advanced base: the flag tells.
   * The flag reaches the CPU side about one 32 kHz cycle after TCNT0 reads
   * 0, so a 0 without the flag is looked at again a moment later. */
  uint32_t now() {
    uint8_t count = TCNT0;
    if (!(TIFR & _BV(OCF0))) {
      if (count != 0)
        return base + count;
      _delay_loop_2(ONE_TOSC_LOOPS);
      if (!(TIFR & _BV(OCF0)))
        return base;
    }
    return base + top + 1 + TCNT0;
  }

  /* Chooses the next compare (interrupts off): when the alarm is due if
   * that is within MAXT ticks, else MAXT, and never nearer than MINDT. Left
   * to the compare interrupt when one is pending or the current period
   * ends too soon for a new OCR0 to take effect. */
  void program() {
    uint8_t count;
    int16_t next;
    uint32_t remaining = MAXT;

    if (TIFR & _BV(OCF0))
      return;
    count = TCNT0;
    if ((int16_t)count + MINDT > top)
      return;
    if (armed) {
      uint32_t elapsed = base + count - alarmT0;
      remaining = elapsed >= alarmDt ? 0 : alarmDt - elapsed;
      if (remaining > MAXT)
        remaining = MAXT;
    }
    /* The period ends (and the interrupt comes) at base + OCR0 + 1. */
    next = (int16_t)count + (int16_t)remaining - 1;
    if (next > MAXT)
      next = MAXT;
    if (next < (int16_t)count + MINDT)
      next = (int16_t)count + MINDT;
    if ((uint8_t)next != top) {
      while (ASSR & _BV(OCR0UB))
        ;
      OCR0 = (uint8_t)next;
      top = (uint8_t)next;
    }
  }

  command error_t Init.init() {
    /* The datasheet's order for starting an asynchronous Timer0: its
     * interrupts off, clock source, registers, wait until they have reached
     * the 32 kHz domain, clear stale flags, interrupt on. */
    atomic {
      TIMSK &= ~(_BV(OCIE0) | _BV(TOIE0));
      ASSR |= _BV(AS0);
      TCNT0 = 0;
      OCR0 = MAXT;
      TCCR0 = TCCR0_SETTING;
      atm128_wait_timer0_async();
      TIFR = _BV(OCF0) | _BV(TOV0);
      base = 0;
      top = MAXT;
      armed = FALSE;
      TIMSK |= _BV(OCIE0);
    }
    return SUCCESS;
  }

  ATM128_ISR(TIMER0_COMP_vect) {
    uint32_t previous = base;

    base += (uint32_t)top + 1;
    /* When this interrupt woke the MCU from power-save, TCNT0 reads its value
     * from before the sleep until the next 32 kHz edge, and the interrupt
     * logic needs one 32 kHz cycle before the next sleep. The datasheet's
     * remedy for both: write TCCR0 and wait until the write has crossed over
     * (its busy flag clears on a 32 kHz edge). */
    TCCR0 = TCCR0_SETTING;
    while (ASSR & _BV(TCR0UB))
      ;
    if (base < previous)
      signal Counter.overflow();
    if (armed && base + TCNT0 - alarmT0 >= alarmDt) {
      armed = FALSE;
      signal Alarm.fired();
    }
    program();
  }

  async command void Alarm.startAt(uint32_t t0, uint32_t dt) {
    atomic {
      alarmT0 = t0;
      alarmDt = dt;
      armed = TRUE;
      program();
    }
  }

  async command void Alarm.start(uint32_t dt) {
    atomic call Alarm.startAt(now(), dt);
  }

  async command void Alarm.stop() {
    atomic armed = FALSE;
  }

  async command bool Alarm.isRunning() {
    atomic return armed;
  }

  async command uint32_t Alarm.getNow() {
    atomic return now();
  }

  async command uint32_t Alarm.getAlarm() {
    atomic return alarmT0 + alarmDt;
  }

  async command uint32_t Counter.get() {
    atomic return now();
  }

  /* The 32-bit time has wrapped in hardware but the interrupt that reports
   * it has not run yet. */
  async command bool Counter.isOverflowPending() {
    atomic return (TIFR & _BV(OCF0)) && base + top + 1 < base;
  }

  async command void Counter.clearOverflow() { }

  default async event void Alarm.fired() { }
  default async event void Counter.overflow() { }
}
