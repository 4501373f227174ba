#include "RoomProtocol.h"

/* The mote's side of the room over the radio: a room node (node 0,
 * apps/RoomNode) beacons each iteration and answers the acts
 * (RoomProtocol.h). The same on the Mica2 and in the simulator. */
configuration RadioRoomC {
  provides interface Room;
  provides interface TrafficLog as RoomLog;
}
implementation {
  components RadioRoomP, ActiveMessageC;
  components new AMSenderC(AM_ROOM_ACT) as ActSender;
  components new AMReceiverC(AM_ROOM_BEACON) as BeaconReceiver;
  components new AMReceiverC(AM_ROOM_OUTCOME) as OutcomeReceiver;
  components new TimerMilliC() as AnswerTimer;
  components new TimerMilliC() as SlotTimer;

  Room = RadioRoomP;
  RoomLog = RadioRoomP;
  RadioRoomP.ActSend -> ActSender;
  RadioRoomP.Acks -> ActSender;
  RadioRoomP.Beacon -> BeaconReceiver;
  RadioRoomP.Outcome -> OutcomeReceiver;
  RadioRoomP.AMPacket -> ActiveMessageC;
  RadioRoomP.AnswerTimer -> AnswerTimer;
  RadioRoomP.SlotTimer -> SlotTimer;
}
