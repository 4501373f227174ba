/* The room on a testbed of Mica2 motes: the room node (node 0,
 * apps/RoomNode) over the CC1000. */
configuration RoomC {
  provides interface Room;
  provides interface TrafficLog as RoomLog;
}
implementation {
  components RadioRoomC;
  Room = RadioRoomC;
  RoomLog = RadioRoomC;
}
