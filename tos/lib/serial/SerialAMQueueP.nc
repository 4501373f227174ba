#include "Serial.h"

configuration SerialAMQueueP {
  provides interface Send[uint8_t client];
}
implementation {
  components new AMQueueImplP(uniqueCount(UQ_SERIALQUEUE_SEND)) as Queue, SerialActiveMessageC;

  Send = Queue;
  Queue.AMSend -> SerialActiveMessageC;
  Queue.AMPacket -> SerialActiveMessageC;
  Queue.Packet -> SerialActiveMessageC;
}
