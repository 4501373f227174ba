/* TEP 107's order for one simulated mote; the task loop is the event queue. */
module SimMainP @safe() {
  provides interface Boot;
  uses interface Scheduler;
  uses interface Init as PlatformInit;
  uses interface Init as SoftwareInit;
}
implementation {
  void sim_main_start_mote() @C() @spontaneous() {
    call Scheduler.init();
    call PlatformInit.init();
    while (call Scheduler.runNextTask());
    call SoftwareInit.init();
    while (call Scheduler.runNextTask());
    signal Boot.booted();
  }

  int sim_app_max_motes() @C() @spontaneous() {
    return TOSH_NUM_NODES;
  }

  default command error_t PlatformInit.init() { return SUCCESS; }
  default command error_t SoftwareInit.init() { return SUCCESS; }
  default event void Boot.booted() { }
}
