/* nesC maps `task` and `post` onto TaskBasic here (-fnesc-scheduler). */
configuration TinySchedulerC {
  provides interface Scheduler;
  provides interface TaskBasic[uint8_t id];
}
implementation {
  components SchedulerBasicP, TaskQueueP, McuSleepC;

  Scheduler = SchedulerBasicP;
  TaskBasic = SchedulerBasicP;
  SchedulerBasicP.TaskQueue -> TaskQueueP;
  SchedulerBasicP.McuSleep -> McuSleepC;
}
