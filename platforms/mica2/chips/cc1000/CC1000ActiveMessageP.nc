#include "AMHeader.h"
#include "CC1000Msg.h"

/* Active messages over the CC1000 (TEP 116). Receive gets the frames for
 * this mote or for broadcast, Snoop the others; the group is stamped on
 * send and not filtered on receive. Every unicast is acknowledged by the
 * link layer, so requestAck always succeeds and noAck always fails. */
module CC1000ActiveMessageP @safe() {
  provides {
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface Receive as Snoop[am_id_t id];
    interface PacketAcknowledgements;
  }
  uses {
    interface Send as SubSend;
    interface Receive as SubReceive;
    interface Packet;
    interface AMPacket;
  }
}
implementation {
  /* AMHeaderP reads this link layer's header as an am_header_t. */
  enum { HEADER_IS_AM_HEADER = 1 / (sizeof(cc1000_header_t) == sizeof(am_header_t)) };

  message_t* sending;   /* accepted below and not yet done */

  /* The header is written only once the frame is sure not to be on air: a
   * buffer sent again before its sendDone must not change under the
   * engine. */
  command error_t AMSend.send[am_id_t id](am_addr_t addr, message_t* msg, uint8_t len) {
    cc1000_header_t* h = cc1k_header(msg);
    error_t result;
    if (sending != NULL)
      return EBUSY;
    if (len > call Packet.maxPayloadLength())
      return ESIZE;
    h->dest = addr;
    h->source = call AMPacket.address();
    h->length = len;
    h->group = call AMPacket.localGroup();
    h->type = id;
    result = call SubSend.send(msg, len);
    if (result == SUCCESS)
      sending = msg;
    return result;
  }

  command error_t AMSend.cancel[am_id_t id](message_t* msg) {
    return call SubSend.cancel(msg);
  }

  event void SubSend.sendDone(message_t* msg, error_t error) {
    sending = NULL;
    signal AMSend.sendDone[cc1k_header(msg)->type](msg, error);
  }

  command uint8_t AMSend.maxPayloadLength[am_id_t id]() {
    return call Packet.maxPayloadLength();
  }

  command void* AMSend.getPayload[am_id_t id](message_t* msg, uint8_t len) {
    return call Packet.getPayload(msg, len);
  }

  event message_t* SubReceive.receive(message_t* msg, void* payload, uint8_t len) {
    am_id_t type = cc1k_header(msg)->type;
    if (call AMPacket.isForMe(msg))
      return signal Receive.receive[type](msg, payload, len);
    return signal Snoop.receive[type](msg, payload, len);
  }

  async command error_t PacketAcknowledgements.requestAck(message_t* m) { return SUCCESS; }
  async command error_t PacketAcknowledgements.noAck(message_t* m) { return FAIL; }
  async command bool PacketAcknowledgements.wasAcked(message_t* m) {
    return (cc1k_metadata(m)->metadataBits & CC1K_ACKED) != 0;
  }

  default event message_t* Receive.receive[am_id_t id](message_t* m, void* p, uint8_t len) { return m; }
  default event message_t* Snoop.receive[am_id_t id](message_t* m, void* p, uint8_t len) { return m; }
  default event void AMSend.sendDone[am_id_t id](message_t* m, error_t e) { }
}
