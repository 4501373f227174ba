/* Exercises the TEP 106 scheduler: the order tasks run in, a second post of a
 * pending task, and tasks posted from tasks; and draws from RandomC. Results
 * are module variables the tests read through the simulator. */
configuration TestSchedulerAppC { }
implementation {
  components MainC, TestSchedulerC, RandomC;
  TestSchedulerC.Boot -> MainC;
  TestSchedulerC.Random -> RandomC;
}
