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
  components SimActiveMessageP, new AMHeaderP(TRUE) as Header, ActiveMessageAddressC, MainC;

  MainC.SoftwareInit -> SimActiveMessageP;
  SimActiveMessageP.Packet -> Header;
  SimActiveMessageP.AMPacket -> Header;
  Header.ActiveMessageAddress -> ActiveMessageAddressC;

  SplitControl = SimActiveMessageP;
  AMSend = SimActiveMessageP;
  Receive = SimActiveMessageP.Receive;
  Snoop = SimActiveMessageP.Snoop;
  Packet = Header;
  AMPacket = Header;
  PacketAcknowledgements = SimActiveMessageP;
}
