/* AM semantics on the simulated radio. Mote 0 sends; motes 1 and 2 receive.
 * Every mote counts what reaches Receive and Snoop, and checks the buffer
 * swap by returning a different buffer each time. */
configuration TestAMAppC { }
implementation {
  components MainC, TestAMC as App, ActiveMessageC;
  components new AMSenderC(10) as SendA, new AMSenderC(11) as SendB;
  components new AMReceiverC(10) as ReceiveA, new AMReceiverC(11) as ReceiveB;
  components new AMSnooperC(11) as SnoopB;
  components new TimerMilliC();

  App.Boot -> MainC;
  App.RadioControl -> ActiveMessageC;
  App.Timer -> TimerMilliC;
  App.SendA -> SendA;
  App.SendB -> SendB;
  App.Acks -> SendB;
  App.AMPacket -> SendA;
  App.ReceiveA -> ReceiveA;
  App.ReceiveB -> ReceiveB;
  App.SnoopB -> SnoopB;
}
