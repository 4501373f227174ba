#include "Timer.h"

configuration HilTimerMilliC {
  provides interface Init;
  provides interface Timer<TMilli> as TimerMilli[uint8_t num];
  provides interface LocalTime<TMilli>;
}
implementation {
  components SimAlarmMilliP, new AlarmToTimerC(TMilli),
    new VirtualizeTimerC(TMilli, uniqueCount(UQ_TIMER_MILLI)),
    new CounterToLocalTimeC(TMilli), MainC;

  MainC.SoftwareInit -> SimAlarmMilliP;
  Init = SimAlarmMilliP;
  TimerMilli = VirtualizeTimerC;
  VirtualizeTimerC.TimerFrom -> AlarmToTimerC;
  AlarmToTimerC.Alarm -> SimAlarmMilliP;
  LocalTime = CounterToLocalTimeC;
  CounterToLocalTimeC.Counter -> SimAlarmMilliP;
}
