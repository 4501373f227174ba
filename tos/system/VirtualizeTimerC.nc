/* Many timers on one (TEP 102): each virtual timer keeps its own t0 and dt, and
 * the underlying timer is always armed for the earliest of them. Differences
 * of 32-bit times are taken modulo 2^32, so every timer survives the wrap. */
generic module VirtualizeTimerC(typedef precision_tag, int max_timers) @safe() {
  provides interface Timer<precision_tag> as Timer[uint8_t num];
  uses interface Timer<precision_tag> as TimerFrom;
}
implementation {
  enum { NUM_TIMERS = max_timers };

  typedef struct {
    uint32_t t0;
    uint32_t dt;
    bool isoneshot : 1;
    bool isrunning : 1;
  } timer_t;

  timer_t m_timers[NUM_TIMERS];

  task void updateFromTimer();

  /* `now` is read once, before the handlers run. A timer a handler starts
   * takes its t0 from the clock then, which may be past `now` if the
   * handlers before it took a tick or more: now - t0 is then "negative",
   * and unsigned it would read as long expired and fire the timer at once.
   * (A room node whose beacon handler tags a frame, 0.7 ms, had its act
   * window close as soon as it opened.) */
  void fireTimers(uint32_t now) {
    uint8_t num;
    for (num = 0; num < NUM_TIMERS; num++) {
      timer_t* timer = &m_timers[num];
      uint32_t elapsed = now - timer->t0;
      if (timer->isrunning && (int32_t)elapsed >= 0 && elapsed >= timer->dt) {
        if (timer->isoneshot)
          timer->isrunning = FALSE;
        else
          timer->t0 += timer->dt;
        signal Timer.fired[num]();
      }
    }
    post updateFromTimer();
  }

  task void updateFromTimer() {
    uint32_t now = call TimerFrom.getNow();
    uint32_t soonest = 0;
    bool any = FALSE;
    uint8_t num;

    for (num = 0; num < NUM_TIMERS; num++) {
      timer_t* timer = &m_timers[num];
      if (timer->isrunning) {
        uint32_t elapsed = now - timer->t0;
        uint32_t remaining = elapsed >= timer->dt ? 0 : timer->dt - elapsed;
        if (!any || remaining < soonest)
          soonest = remaining;
        any = TRUE;
      }
    }
    if (!any)
      call TimerFrom.stop();
    else
      call TimerFrom.startOneShotAt(now, soonest);
  }

  event void TimerFrom.fired() {
    fireTimers(call TimerFrom.getNow());
  }

  void startTimer(uint8_t num, uint32_t t0, uint32_t dt, bool isoneshot) {
    timer_t* timer = &m_timers[num];
    timer->t0 = t0;
    timer->dt = dt;
    timer->isoneshot = isoneshot;
    timer->isrunning = TRUE;
    post updateFromTimer();
  }

  command void Timer.startPeriodic[uint8_t num](uint32_t dt) {
    startTimer(num, call TimerFrom.getNow(), dt, FALSE);
  }
  command void Timer.startOneShot[uint8_t num](uint32_t dt) {
    startTimer(num, call TimerFrom.getNow(), dt, TRUE);
  }
  command void Timer.startPeriodicAt[uint8_t num](uint32_t t0, uint32_t dt) {
    startTimer(num, t0, dt, FALSE);
  }
  command void Timer.startOneShotAt[uint8_t num](uint32_t t0, uint32_t dt) {
    startTimer(num, t0, dt, TRUE);
  }
  command void Timer.stop[uint8_t num]() {
    m_timers[num].isrunning = FALSE;
    post updateFromTimer();
  }
  command bool Timer.isRunning[uint8_t num]() { return m_timers[num].isrunning; }
  command bool Timer.isOneShot[uint8_t num]() { return m_timers[num].isoneshot; }
  command uint32_t Timer.getNow[uint8_t num]() { return call TimerFrom.getNow(); }
  command uint32_t Timer.gett0[uint8_t num]() { return m_timers[num].t0; }
  command uint32_t Timer.getdt[uint8_t num]() { return m_timers[num].dt; }

  default event void Timer.fired[uint8_t num]() { }
}
