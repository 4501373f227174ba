generic configuration SerialAMReceiverC(am_id_t amId) {
  provides {
    interface Receive;
    interface Packet;
    interface AMPacket;
  }
}
implementation {
  components SerialActiveMessageC;

  Receive = SerialActiveMessageC.Receive[amId];
  Packet = SerialActiveMessageC;
  AMPacket = SerialActiveMessageC;
}
