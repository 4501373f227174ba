configuration TinySchedulerC {
  provides interface Scheduler;
  provides interface TaskBasic[uint8_t id];
}
implementation {
  components SimSchedulerBasicP, TaskQueueP;

  Scheduler = SimSchedulerBasicP;
  TaskBasic = SimSchedulerBasicP;
  SimSchedulerBasicP.TaskQueue -> TaskQueueP;
}
