/* Sends back, to broadcast, every serial AM packet of type 6 it receives:
 * exercises both directions of the serial stack, acks included. */
configuration SerialEchoAppC { }
implementation {
  components MainC, SerialEchoC, SerialActiveMessageC;
  components new SerialAMSenderC(6), new SerialAMReceiverC(6);

  SerialEchoC.Boot -> MainC;
  SerialEchoC.SerialControl -> SerialActiveMessageC;
  SerialEchoC.Send -> SerialAMSenderC;
  SerialEchoC.Receive -> SerialAMReceiverC;
}
