configuration ActiveMessageC {
  provides {
    interface SplitControl;
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface Receive as Snoop[am_id_t id];
    interface Packet;
    interface AMPacket;
    interface PacketAcknowledgements;
  }
}
implementation {
  components SimActiveMessageP, ActiveMessageAddressC, MainC;

  MainC.SoftwareInit -> SimActiveMessageP;
  SimActiveMessageP.ActiveMessageAddress -> ActiveMessageAddressC;

  SplitControl = SimActiveMessageP;
  AMSend = SimActiveMessageP;
  Receive = SimActiveMessageP.Receive;
  Snoop = SimActiveMessageP.Snoop;
  Packet = SimActiveMessageP;
  AMPacket = SimActiveMessageP;
  PacketAcknowledgements = SimActiveMessageP;
}
