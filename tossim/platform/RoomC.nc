/* The room in the simulator: the environment model of tossim/core/sim_room.c,
 * configured by the batch runner or the Python API before the motes boot. */
configuration RoomC {
  provides interface Room;
}
implementation {
  components SimRoomP, MainC;
  Room = SimRoomP;
  MainC.SoftwareInit -> SimRoomP;
}
