#include "Timer.h"

/* TimerMilliC's provider on the Mica2: virtual millisecond timers on one
 * Timer, on the Timer0 Alarm; LocalTime from the same Counter. */
configuration HilTimerMilliC {
  provides interface Init;
  provides interface Timer<TMilli> as TimerMilli[uint8_t num];
  provides interface LocalTime<TMilli>;
}
implementation {
  components AlarmCounterMilliP, new AlarmToTimerC(TMilli),
    new VirtualizeTimerC(TMilli, uniqueCount(UQ_TIMER_MILLI)),
    new CounterToLocalTimeC(TMilli), MainC;

  MainC.SoftwareInit -> AlarmCounterMilliP;
  Init = AlarmCounterMilliP;
  TimerMilli = VirtualizeTimerC;
  VirtualizeTimerC.TimerFrom -> AlarmToTimerC;
  AlarmToTimerC.Alarm -> AlarmCounterMilliP;
  LocalTime = CounterToLocalTimeC;
  CounterToLocalTimeC.Counter -> AlarmCounterMilliP;
}
