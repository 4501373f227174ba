/* TEP 106 scheduler for a real MCU: tasks run to completion in FIFO order and
 * the MCU sleeps when none is pending. */
module SchedulerBasicP @safe() {
  provides interface Scheduler;
  provides interface TaskBasic[uint8_t id];
  uses interface TaskQueue;
  uses interface McuSleep;
}
implementation {
  /* Every task runs through this one function, kept out of line so that the
   * chip harness can see a task begin (its id in r24) and end (its return):
   * the handler table of `make mica2 handlers` is measured that way. Four
   * cycles a task. */
  void runTask(uint8_t id) __attribute__((noinline)) {
    signal TaskBasic.runTask[id]();
  }

  command void Scheduler.init() {
    atomic call TaskQueue.init();
  }

  command bool Scheduler.runNextTask() {
    uint8_t id;
    atomic {
      if (call TaskQueue.isEmpty())
        return FALSE;
      id = call TaskQueue.pop();
    }
    runTask(id);
    return TRUE;
  }

  command void Scheduler.taskLoop() {
    for (;;) {
      uint8_t id;
      atomic {
        /* Sleep inside the atomic section: the MCU wakes on the interrupt that
         * posts the next task, so no post slips between test and sleep. */
        while (call TaskQueue.isEmpty())
          call McuSleep.sleep();
        id = call TaskQueue.pop();
      }
      runTask(id);
    }
  }

  async command error_t TaskBasic.postTask[uint8_t id]() {
    atomic return call TaskQueue.push(id) ? SUCCESS : EBUSY;
  }

  default event void TaskBasic.runTask[uint8_t id]() { }
}
