/* Packets of one AM type addressed to other motes. */
generic configuration AMSnooperC(am_id_t AMId) {
  provides {
    interface Receive;
    interface Packet;
    interface AMPacket;
  }
}
implementation {
  components ActiveMessageC;

  Receive = ActiveMessageC.Snoop[AMId];
  Packet = ActiveMessageC;
  AMPacket = ActiveMessageC;
}
