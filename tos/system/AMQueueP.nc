/* The radio's send queue: one slot per AMSenderC, served round-robin. */
configuration AMQueueP {
  provides interface Send[uint8_t client];
}
implementation {
  components new AMQueueImplP(uniqueCount(UQ_AMQUEUE_SEND)) as Queue, ActiveMessageC;

  Send = Queue;
  Queue.AMSend -> ActiveMessageC;
  Queue.AMPacket -> ActiveMessageC;
  Queue.Packet -> ActiveMessageC;
}
