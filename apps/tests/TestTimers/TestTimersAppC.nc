/* Ten virtual millisecond timers at once: periodic, one-shot, stopped and
 * restarted. Every firing is logged on the dbg channel TestTimers as
 * `fired <timer> <local ms> <sim ticks>`. */
configuration TestTimersAppC { }
implementation {
  components MainC, TestTimersC as App;
  components new TimerMilliC() as T0, new TimerMilliC() as T1, new TimerMilliC() as T2,
    new TimerMilliC() as T3, new TimerMilliC() as T4, new TimerMilliC() as T5,
    new TimerMilliC() as T6, new TimerMilliC() as T7, new TimerMilliC() as T8,
    new TimerMilliC() as T9;

  App.Boot -> MainC;
  App.Timer[0] -> T0;
  App.Timer[1] -> T1;
  App.Timer[2] -> T2;
  App.Timer[3] -> T3;
  App.Timer[4] -> T4;
  App.Timer[5] -> T5;
  App.Timer[6] -> T6;
  App.Timer[7] -> T7;
  App.Timer[8] -> T8;
  App.Timer[9] -> T9;
}
