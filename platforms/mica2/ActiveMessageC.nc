/* The Mica2's radio as TinyOS names it: active messages over the CC1000. */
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
  components CC1000ActiveMessageC as Radio;

  SplitControl = Radio;
  AMPacket = Radio;
  PacketAcknowledgements = Radio;
#ifdef AM_AUTH
  /* Every frame authenticated (tos/lib/auth). */
  components AuthActiveMessageC as Auth;
  Auth.SubSend -> Radio.AMSend;
  Auth.SubReceive -> Radio.Receive;
  Auth.SubSnoop -> Radio.Snoop;
  Auth.SubPacket -> Radio;
  Auth.AMPacket -> Radio;
  AMSend = Auth;
  Receive = Auth.Receive;
  Snoop = Auth.Snoop;
  Packet = Auth;
#else
  AMSend = Radio;
  Receive = Radio.Receive;
  Snoop = Radio.Snoop;
  Packet = Radio;
#endif
}
