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
  AMPacket = Header;
  PacketAcknowledgements = SimActiveMessageP;
#ifdef AM_AUTH
  /* Every frame authenticated (tos/lib/auth), as on the Mica2. */
  components AuthActiveMessageC as Auth;
  Auth.SubSend -> SimActiveMessageP.AMSend;
  Auth.SubReceive -> SimActiveMessageP.Receive;
  Auth.SubSnoop -> SimActiveMessageP.Snoop;
  Auth.SubPacket -> Header;
  Auth.AMPacket -> Header;
  AMSend = Auth;
  Receive = Auth.Receive;
  Snoop = Auth.Snoop;
  Packet = Auth;
#else
  AMSend = SimActiveMessageP;
  Receive = SimActiveMessageP.Receive;
  Snoop = SimActiveMessageP.Snoop;
  Packet = Header;
#endif
}
