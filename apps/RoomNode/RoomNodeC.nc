#include "RoomProtocol.h"
#include "RoomNode.h"
#include "LightGrid.h"

/* The room node's wiring (RoomNodeP), without a top level of its own, so
 * that the simulator can run it on node 0 next to the motes' image (make
 * sim ROOM=node in apps/LightGrid); RoomNodeAppC is the Mica2 image. */
configuration RoomNodeC { }
implementation {
  components MainC, RoomNodeP as Room, LedsC;
  components ActiveMessageC, SerialActiveMessageC;
  components new AMSenderC(AM_ROOM_BEACON) as BeaconSender;
  components new AMSenderC(AM_ROOM_OUTCOME) as OutcomeSender;
  components new AMReceiverC(AM_ROOM_ACT) as ActReceiver;
  components new TimerMilliC() as BeaconTimer;
  components new TimerMilliC() as WindowTimer;
  components new TimerMilliC() as RetryTimer;
  components new SerialAMSenderC(AM_ROOM_ITERATION) as IterationSender;
  components new SerialAMSenderC(AM_ROOM_MOTE) as MoteSender;
  components new SerialAMSenderC(AM_ROOM_STATUS) as StatusSender;
  components new SerialAMSenderC(AM_LIGHTGRID_ERROR) as ErrorSender;

  Room.Boot -> MainC;
  Room.RadioControl -> ActiveMessageC;
  Room.SerialControl -> SerialActiveMessageC;
  Room.BeaconSend -> BeaconSender;
  Room.OutcomeSend -> OutcomeSender;
  Room.ActReceive -> ActReceiver;
  Room.AMPacket -> ActiveMessageC;
  Room.BeaconTimer -> BeaconTimer;
  Room.WindowTimer -> WindowTimer;
  Room.RetryTimer -> RetryTimer;
  Room.IterationReport -> IterationSender;
  Room.MoteReport -> MoteSender;
  Room.StatusReport -> StatusSender;
  Room.ErrorSend -> ErrorSender;
  Room.Leds -> LedsC;
#ifdef AM_AUTH
  components AuthActiveMessageC;
  Room.AuthStats -> AuthActiveMessageC;
#endif
}
