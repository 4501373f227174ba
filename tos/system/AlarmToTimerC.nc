/* A Timer over one 32-bit Alarm: the alarm's async fired becomes a task, and a
 * periodic timer re-arms from the alarm time so that periods never drift. */
generic module AlarmToTimerC(typedef precision_tag) @safe() {
  provides interface Timer<precision_tag>;
  uses interface Alarm<precision_tag, uint32_t>;
}
implementation {
  uint32_t m_dt;
  bool m_oneshot;
  bool m_running;

  void start(uint32_t t0, uint32_t dt, bool oneshot) {
    m_dt = dt;
    m_oneshot = oneshot;
    m_running = TRUE;
    call Alarm.startAt(t0, dt);
  }

  task void fired() {
    /* Stopped, or started again, after the alarm fired but before this task
     * ran: that alarm no longer counts. */
    if (!m_running || call Alarm.isRunning())
      return;
    if (m_oneshot)
      m_running = FALSE;
    else
      start(call Alarm.getAlarm(), m_dt, FALSE);
    signal Timer.fired();
  }

  async event void Alarm.fired() { post fired(); }

  command void Timer.startPeriodic(uint32_t dt) { start(call Alarm.getNow(), dt, FALSE); }
  command void Timer.startOneShot(uint32_t dt) { start(call Alarm.getNow(), dt, TRUE); }
  command void Timer.startPeriodicAt(uint32_t t0, uint32_t dt) { start(t0, dt, FALSE); }
  command void Timer.startOneShotAt(uint32_t t0, uint32_t dt) { start(t0, dt, TRUE); }

  command void Timer.stop() {
    m_running = FALSE;
    call Alarm.stop();
  }

  command bool Timer.isRunning() { return m_running; }
  command bool Timer.isOneShot() { return m_oneshot; }
  command uint32_t Timer.getNow() { return call Alarm.getNow(); }
  command uint32_t Timer.gett0() { return call Alarm.getAlarm() - m_dt; }
  command uint32_t Timer.getdt() { return m_dt; }
}
