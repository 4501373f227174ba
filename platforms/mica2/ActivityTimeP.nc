#include "Timer.h"
#include "hardware.h"
#include "RadioActivity.h"

/* The Mica2's ActivityTime, measured on the chip.
 *
 * CPU: Timer3 counts CPU cycles (clk/1). It is restarted from 0 whenever
 * the MCU wakes up (McuActivity.woken: from McuSleepC after the sleep
 * instruction, or before that from the radio's interrupt handlers, which
 * are what wake the MCU most, so that their runs count), and the count it
 * has reached as the MCU next goes to sleep (McuActivity.sleeping, the last
 * thing before the sleep instruction) is added to `cycles`. So only awake
 * time is counted, whatever the sleep mode, and whether Timer3 runs while
 * the MCU sleeps (it does in IDLE, and always in simavr 1.6) or not (in
 * power-save the chip stops it). An awake stretch longer than one lap of
 * the 16-bit count (65536 cycles, 8.9 ms) is covered by the overflow
 * interrupt, which adds a lap; it is on only while the MCU is awake
 * (goingToSleep turns it off before McuSleepC picks the mode, since an
 * enabled Timer3 interrupt would mean IDLE). Whole units of 5 ms are
 * carried from `cycles` into `ms` before it reaches 2^31, so neither wraps
 * for 49 days of active time.
 *
 * The cycles from the last read of Timer3 to the sleep instruction and
 * from the wake-up to the restart are added at the restart
 * (SLEEP_CYCLES, RESUME_CYCLES, counted in this build's code). An
 * interrupt handler that calls woken() has, before that, taken the chip's
 * 4 cycles of wake-up and 4 of response (which simavr 1.6 does not spend),
 * the vector's jump, its prologue and its register saves: INTERRUPT_CYCLES
 * and 2 cycles a byte the stack has grown by since the sleep. Not counted:
 * the run of any other handler that wakes the MCU (Timer0's compare, the
 * UART's) until McuSleepC's woken().
 *
 * From reset until Boot.booted the MCU never sleeps: Timer3 counts that
 * stretch at clk/1024 from the first instructions on (bootClock, in the C
 * runtime's .init3 section, before .data and .bss are set up), and
 * Boot.booted turns its count into cycles and switches it to clk/1.
 *
 * Radio: RadioActivity.changed (CC1000ControlP, at every write of the
 * CC1000's MAIN register) stamps each change of state with the millisecond
 * counter (1/1024 s) and adds the time spent receiving or transmitting.
 * Before Boot.booted that counter may not run yet (the radio calibrates in
 * SoftwareInit), so until then the stamps come from the clk/1024 boot
 * clock; Boot.booted ties the two together, so stamps are 1/1024 s since
 * reset throughout.
 *
 * The three values are milliseconds (1/1000 s), as the simulator's. Timer3
 * belongs to this component. */
module ActivityTimeP @safe() {
  provides interface ActivityTime;
  provides interface McuActivity;
  uses interface RadioActivity;
  uses interface LocalTime<TMilli>;
  uses interface Boot;
}
implementation {
  enum {
    T3_CLK1 = _BV(CS30),
    T3_CLK1024 = _BV(CS32) | _BV(CS30),
    BOOT_TICK_CYCLES = 1024,
    RETURN_BYTES = 2,         /* an interrupt's return address */
    CALL_BYTES = 2,           /* woken() is called, not inlined */
    /* Cycles of the sleep path Timer3 does not see, counted in this
     * build's code: from the read of TCNT3 in sleeping() to the sleep
     * instruction (15); after the sleep, nop and cli (2), then the call
     * of woken() and woken() up to the restart (10); in an interrupt
     * handler, the chip's wake-up and response (8), the vector's jmp (3),
     * the prologue's in, eor, in (3), woken() up to the restart (10), and
     * 2 for each byte the prologue pushed. */
    SLEEP_CYCLES = 15,
    RESUME_CYCLES = 12,
    INTERRUPT_CYCLES = 24,
  };
  /* (Not enums: these do not fit an int.) */
#define ACTIVITY_CARRY_CYCLES 1207959552UL   /* 32768 x 5 ms */
#define ACTIVITY_CARRY_MS 163840UL
#define ACTIVITY_LAP_CYCLES 65536UL
#define ACTIVITY_HALF_LAP 0x8000U            /* a count below this after a pending overflow is past it */

  uint32_t cycles;      /* active cycles not yet carried into ms, below 2^31 */
  uint16_t segment;     /* Timer3's count at the last sleep, not yet in cycles */
  uint32_t ms;          /* active milliseconds carried, a multiple of 5 */
  bool asleep;
  uint16_t spBase;      /* the stack pointer in woken() if McuSleepC calls it */
  bool booted;

  uint8_t radio = RADIO_ACTIVITY_OFF;
  uint32_t radioSince;  /* 1/1024 s since reset at the last change of state */
  uint32_t rxTicks, txTicks;
  uint32_t tickOffset;  /* 1/1024 s since reset = LocalTime + tickOffset, once booted */

  /* Timer3 on at clk/1024 right after reset (the C runtime's .init2 has
   * set up r1 and the stack; this is the 10th or so cycle). */
  void ActivityTimeP_bootClock(void) __attribute__((naked, used, section(".init3"))) @spontaneous() @C() {
    TCCR3B = T3_CLK1024;
  }

  /* The boot clock in 1/1024 s: 1024 cycles a count, 7200 a tick. */
  uint32_t bootTicks() __attribute__((noinline)) {
    return (uint32_t)TCNT3 * 32 / 225;
  }

  uint32_t radioNow() __attribute__((noinline)) {
    return booted ? call LocalTime.get() + tickOffset : bootTicks();
  }

  /* Stores a count of cycles, carrying whole units of 5 ms into ms before
   * it reaches 2^31. */
  inline void store(uint32_t c) __attribute__((always_inline)) {
    if (c & 0x80000000UL) {
      c -= ACTIVITY_CARRY_CYCLES;
      ms += ACTIVITY_CARRY_MS;
    }
    cycles = c;
  }

  event void Boot.booted() {
    atomic {
      uint16_t count = TCNT3;

      tickOffset = bootTicks() - call LocalTime.get();
      TCCR3B = T3_CLK1;
      TCNT3 = 0;
      ETIFR = _BV(TOV3);
      ETIMSK |= _BV(TOIE3);
      /* Half a count for the part of a count the boot clock has run. */
      cycles = (uint32_t)count * BOOT_TICK_CYCLES + BOOT_TICK_CYCLES / 2;
      booted = TRUE;
    }
  }

  async command void McuActivity.goingToSleep() {
    ETIMSK &= ~_BV(TOIE3);
    spBase = SP - CALL_BYTES - RETURN_BYTES;
  }

  /* The read of TCNT3 is as late as it can be. */
  async command void McuActivity.sleeping() {
    uint16_t count;
    asleep = TRUE;
    count = TCNT3;
    segment = count;
    /* An overflow since goingToSleep turned its interrupt off: a lap if it
     * came before the read. Rare, so its extra cycles here do not matter. */
    if ((ETIFR & _BV(TOV3)) && count < ACTIVITY_HALF_LAP)
      cycles += ACTIVITY_LAP_CYCLES;
  }

  /* The rest of a wake-up, after Timer3's restart; sp is the stack
   * pointer in woken(). */
  void resume(uint16_t sp) __attribute__((noinline)) {
    uint16_t extra;
    /* Bytes an interrupt handler saved on the stack: 2 cycles each. */
    int16_t saved = spBase - sp;

    ETIFR = _BV(TOV3);
    ETIMSK |= _BV(TOIE3);
    asleep = FALSE;
    if (saved > 0)
      extra = SLEEP_CYCLES + INTERRUPT_CYCLES + 2 * (uint16_t)saved;
    else
      extra = SLEEP_CYCLES + RESUME_CYCLES;
    /* cycles + segment + extra, the 16-bit sum's carry kept apart */
    {
      uint16_t sum = segment + extra;
      uint32_t c = cycles + sum;
      if (sum < extra)
        c += ACTIVITY_LAP_CYCLES;
      store(c);
    }
  }

  async command void McuActivity.woken() {
    if (asleep) {
      TCNT3 = 0;
      resume(SP);
    }
  }

  ATM128_ISR(TIMER3_OVF_vect) {
    store(cycles + ACTIVITY_LAP_CYCLES);
  }

  uint32_t activeMs() __attribute__((noinline)) {
    uint32_t c, m;
    atomic {
      m = ms;
      if (!booted)
        c = (uint32_t)TCNT3 * BOOT_TICK_CYCLES + BOOT_TICK_CYCLES / 2;
      else if (asleep)
        /* Read by an interrupt handler that woke the MCU, before woken(). */
        c = cycles + segment;
      else {
        uint16_t count = TCNT3;
        c = cycles + count;
        /* An overflow whose interrupt has not run yet (a count read just
         * before it has not wrapped). */
        if ((ETIFR & _BV(TOV3)) && count < ACTIVITY_HALF_LAP)
          c += ACTIVITY_LAP_CYCLES;
      }
    }
    /* 36864 cycles (9 x 4096) are 5 ms: whole units of 4096 cycles, x 5 / 9
     * (at most 1 ms below the exact quotient, which stays in 32 bits). */
    return m + ((c >> 12) * 5) / 9;
  }

  async command uint32_t ActivityTime.cpuActiveMs() {
    return activeMs();
  }

  void change(uint8_t state) __attribute__((noinline)) {
    atomic {
      uint32_t now = radioNow();
      if (radio == RADIO_ACTIVITY_RX)
        rxTicks += now - radioSince;
      else if (radio == RADIO_ACTIVITY_TX)
        txTicks += now - radioSince;
      radio = state;
      radioSince = now;
    }
  }

  async event void RadioActivity.changed(uint8_t state) {
    change(state);
  }

  /* 1/1024 s to ms: x 125 / 128, in two parts to stay in 32 bits. */
  uint32_t toMs(uint32_t ticks) {
    return (ticks >> 7) * 125 + (((ticks & 127) * 125) >> 7);
  }

  uint32_t radioMs(uint8_t state) __attribute__((noinline)) {
    uint32_t ticks;
    atomic {
      ticks = state == RADIO_ACTIVITY_RX ? rxTicks : txTicks;
      if (radio == state)
        ticks += radioNow() - radioSince;
    }
    return toMs(ticks);
  }

  async command uint32_t ActivityTime.radioTxMs() {
    return radioMs(RADIO_ACTIVITY_TX);
  }

  async command uint32_t ActivityTime.radioRxMs() {
    return radioMs(RADIO_ACTIVITY_RX);
  }
}
