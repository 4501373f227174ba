#include "AM.h"

/* A sender of one AM type with its own depth-one queue slot (TEP 116). */
generic configuration AMSenderC(am_id_t AMId) {
  provides {
    interface AMSend;
    interface Packet;
    interface AMPacket;
    interface PacketAcknowledgements as Acks;
  }
}
implementation {
  components new AMQueueEntryP(AMId) as Entry;
  components AMQueueP, ActiveMessageC;

  AMSend = Entry;
  Entry.Send -> AMQueueP.Send[unique(UQ_AMQUEUE_SEND)];
  Entry.AMPacket -> ActiveMessageC;

  Packet = ActiveMessageC;
  AMPacket = ActiveMessageC;
  Acks = ActiveMessageC;
}
