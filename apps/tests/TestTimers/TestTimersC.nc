module TestTimersC @safe() {
  uses interface Boot;
  uses interface Timer<TMilli> as Timer[uint8_t id];
}
implementation {
  enum { RESTARTS_AFTER = 3 };

  uint8_t t2Fires;

  event void Boot.booted() {
    dbg("TestTimers", "boot %lu %lld\n", (unsigned long)call Timer.getNow[0](), (long long)sim_time());
    call Timer.startPeriodic[0](100);
    call Timer.startOneShot[1](250);
    call Timer.startPeriodic[2](333);
    call Timer.startPeriodic[4](7);
    call Timer.startPeriodic[5](13);
    call Timer.startPeriodic[6](64);
    call Timer.startPeriodic[7](1000);
    call Timer.startPeriodic[8](1024);
    call Timer.startPeriodic[9](4096);
  }

  event void Timer.fired[uint8_t id]() {
    dbg("TestTimers", "fired %u %lu %lld %u %u\n", id, (unsigned long)call Timer.getNow[id](),
        (long long)sim_time(), call Timer.isRunning[id](), call Timer.isOneShot[id]());
    if (id == 2 && ++t2Fires == RESTARTS_AFTER) {
      call Timer.stop[2]();
      call Timer.startOneShot[3](77);
    } else if (id == 3) {
      call Timer.startPeriodic[2](333);
    }
  }

  default command void Timer.startPeriodic[uint8_t id](uint32_t dt) { }
  default command void Timer.startOneShot[uint8_t id](uint32_t dt) { }
  default command void Timer.stop[uint8_t id]() { }
  default command uint32_t Timer.getNow[uint8_t id]() { return 0; }
  default command bool Timer.isRunning[uint8_t id]() { return FALSE; }
  default command bool Timer.isOneShot[uint8_t id]() { return FALSE; }
}
