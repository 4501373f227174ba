#include "LightGrid.h"

/* The light-grid application: a learner (LearnerC, chosen by DRL=...) driven
 * once per iteration by a timer against the room (RoomC), with counters
 * reported over the serial port. */
configuration LightGridAppC { }
implementation {
  components MainC, LightGridP as App, LedsC, RoomC, LearnerC, TrafficC, ActivityTimeC;
  components new TimerMilliC() as IterationTimer;
  components ActiveMessageC, SerialActiveMessageC;
  components new SerialAMSenderC(AM_LIGHTGRID_STATUS) as StatusSender;
  components new SerialAMSenderC(AM_LIGHTGRID_TRAFFIC) as TrafficSender;

  App.Boot -> MainC;
  App.Iteration -> IterationTimer;
  App.Room -> RoomC;
  App.Learner -> LearnerC;
  App.RadioControl -> ActiveMessageC;
  App.SerialControl -> SerialActiveMessageC;
  App.StatusSend -> StatusSender;
  App.TrafficSend -> TrafficSender;
  App.TrafficLog -> TrafficC;
  App.ActivityTime -> ActivityTimeC;
  App.Leds -> LedsC;
}
