/* The room node of the light grid (node 0, on the MIB510 by the PC):
 * RoomNodeC, alone. */
configuration RoomNodeAppC { }
implementation {
  components RoomNodeC;
}
