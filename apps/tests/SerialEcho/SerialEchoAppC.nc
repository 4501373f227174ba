/* Sends back, to broadcast, every serial AM packet of type 6 it receives:
 * exercises both directions of the serial stack, acks included. The echoes
 * name this mote as their source, in its group (TEP 113's worked example):
 * the app writes both, since the serial stack leaves them as found. */
configuration SerialEchoAppC { }
implementation {
  components MainC, SerialEchoC, SerialActiveMessageC;
  components new SerialAMSenderC(6), new SerialAMReceiverC(6), ActiveMessageAddressC;

  SerialEchoC.Boot -> MainC;
  SerialEchoC.SerialControl -> SerialActiveMessageC;
  SerialEchoC.Send -> SerialAMSenderC;
  SerialEchoC.AMPacket -> SerialAMSenderC;
  SerialEchoC.ActiveMessageAddress -> ActiveMessageAddressC;
  SerialEchoC.Receive -> SerialAMReceiverC;
}
