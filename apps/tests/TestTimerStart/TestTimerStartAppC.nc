/* A timer started from another timer's handler that ran past a clock tick
 * (tests/test_timers_chip.py): on the Mica2, Led0 lights when the first
 * timer fires, then Led1 when the second, started 100 ms later by that
 * handler after a 3 ms busy wait, fires. */
configuration TestTimerStartAppC { }
implementation {
  components MainC, TestTimerStartC as App, LedsC, BusyWaitMicroC;
  components new TimerMilliC() as First, new TimerMilliC() as Second;

  App.Boot -> MainC;
  App.First -> First;
  App.Second -> Second;
  App.Leds -> LedsC;
  App.BusyWait -> BusyWaitMicroC;
}
