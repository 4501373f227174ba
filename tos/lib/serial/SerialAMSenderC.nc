#include "Serial.h"

generic configuration SerialAMSenderC(am_id_t AMId) {
  provides {
    interface AMSend;
    interface Packet;
    interface AMPacket;
    interface PacketAcknowledgements as Acks;
  }
}
implementation {
  components new AMQueueEntryP(AMId) as Entry;
  components SerialAMQueueP, SerialActiveMessageC;

  AMSend = Entry;
  Entry.Send -> SerialAMQueueP.Send[unique(UQ_SERIALQUEUE_SEND)];
  Entry.AMPacket -> SerialActiveMessageC;

  Packet = SerialActiveMessageC;
  AMPacket = SerialActiveMessageC;
  Acks = SerialActiveMessageC;
}
