#include "sim_energy.h"

/* TEP 106 in the simulator: each task runs as its own event,
 * SIM_TASK_LATENCY after the previous one, so tasks interleave with other
 * motes' events as they would with interrupts. */
module SimSchedulerBasicP @safe() {
  provides interface Scheduler;
  provides interface TaskBasic[uint8_t id];
  uses interface TaskQueue;
}
implementation {
  sim_event_t taskEvent;

  void runTaskEvent(sim_event_t* e) {
    call Scheduler.runNextTask();
    if (!call TaskQueue.isEmpty())
      sim_queue_insert(&taskEvent, sim_time() + SIM_TASK_LATENCY);
  }

  command void Scheduler.init() {
    sim_event_init(&taskEvent, SIM_EV_TASK, runTaskEvent);
    call TaskQueue.init();
  }

  command bool Scheduler.runNextTask() {
    uint8_t id;
    if (call TaskQueue.isEmpty())
      return FALSE;
    id = call TaskQueue.pop();
    sim_energy_task(sim_node(), id);
    signal TaskBasic.runTask[id]();
    return TRUE;
  }

  command void Scheduler.taskLoop() { }

  async command error_t TaskBasic.postTask[uint8_t id]() {
    if (!call TaskQueue.push(id))
      return EBUSY;
    if (!sim_event_queued(&taskEvent))
      sim_queue_insert(&taskEvent, sim_time() + SIM_TASK_LATENCY);
    return SUCCESS;
  }

  default event void TaskBasic.runTask[uint8_t id]() { }
}
