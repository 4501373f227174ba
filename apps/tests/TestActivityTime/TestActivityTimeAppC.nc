#include "TestActivityTime.h"

configuration TestActivityTimeAppC { }
implementation {
  components MainC, TestActivityTimeC as App, BusyWaitMicroC, LocalTimeMilliC;
#ifdef ACTIVITY_NO_METER
  components NoActivityTimeP as ActivityTimeC;
#else
  components ActivityTimeC;
#endif
  components new TimerMilliC() as PhaseTimer, new TimerMilliC() as BusyTimer,
    new TimerMilliC() as SendTimer, new TimerMilliC() as ReportTimer,
    new TimerMilliC() as SerialTimer;
  components ActiveMessageC, new AMSenderC(AM_ACTIVITY_FRAME), new AMReceiverC(AM_ACTIVITY_FRAME);
  components SerialActiveMessageC, new SerialAMSenderC(AM_ACTIVITY_TIME_REPORT);

  App.Boot -> MainC;
  App.ActivityTime -> ActivityTimeC;
  App.BusyWait -> BusyWaitMicroC;
  App.LocalTime -> LocalTimeMilliC;
  App.PhaseTimer -> PhaseTimer;
  App.BusyTimer -> BusyTimer;
  App.SendTimer -> SendTimer;
  App.ReportTimer -> ReportTimer;
  App.SerialTimer -> SerialTimer;
  App.RadioControl -> ActiveMessageC;
  App.RadioSend -> AMSenderC;
  App.RadioReceive -> AMReceiverC;
  App.SerialControl -> SerialActiveMessageC;
  App.ReportSend -> SerialAMSenderC;
}
