/* The mote's 1024 Hz counter and its one alarm, on simulated time. The
 * counter is the simulator's clock plus a per-mote offset, wrapped to 32 bits. */
module SimAlarmMilliP @safe() {
  provides interface Init;
  provides interface Alarm<TMilli, uint32_t>;
  provides interface Counter<TMilli, uint32_t>;
}
implementation {
  sim_event_t alarmEvent;
  sim_event_t overflowEvent;
  norace uint32_t alarmAt;   /* norace: the simulator runs one event at a time */

  void alarmFired(sim_event_t* e) { signal Alarm.fired(); }

  void overflowed(sim_event_t* e);

  void scheduleOverflow() {
    uint64_t remaining = 0x100000000ULL - sim_mote_millis(TOS_NODE_ID);
    sim_queue_insert(&overflowEvent, sim_millis_to_time(remaining));
  }

  void overflowed(sim_event_t* e) {
    scheduleOverflow();
    signal Counter.overflow();
  }

  command error_t Init.init() {
    sim_event_init(&alarmEvent, SIM_EV_ALARM, alarmFired);
    sim_event_init(&overflowEvent, SIM_EV_COUNTER, overflowed);
    scheduleOverflow();
    return SUCCESS;
  }

  async command void Alarm.startAt(uint32_t t0, uint32_t dt) {
    uint32_t elapsed = sim_mote_millis(TOS_NODE_ID) - t0;
    alarmAt = t0 + dt;
    if (elapsed >= dt)
      sim_queue_insert(&alarmEvent, sim_time());
    else
      sim_queue_insert(&alarmEvent, sim_millis_to_time(dt - elapsed));
  }

  async command void Alarm.start(uint32_t dt) {
    call Alarm.startAt(sim_mote_millis(TOS_NODE_ID), dt);
  }

  async command void Alarm.stop() { sim_queue_cancel(&alarmEvent); }
  async command bool Alarm.isRunning() { return sim_event_queued(&alarmEvent); }
  async command uint32_t Alarm.getNow() { return sim_mote_millis(TOS_NODE_ID); }
  async command uint32_t Alarm.getAlarm() { return alarmAt; }

  async command uint32_t Counter.get() { return sim_mote_millis(TOS_NODE_ID); }
  async command bool Counter.isOverflowPending() { return FALSE; }
  async command void Counter.clearOverflow() { }

  default async event void Counter.overflow() { }
}
