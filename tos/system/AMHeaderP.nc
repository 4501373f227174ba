#include "AMHeader.h"

/* Packet and AMPacket (TEP 116) over a link layer's 7-byte header, for every
 * AM stack here: the CC1000's, the simulator's radio, the serial link's.
 * With `addressed`, isForMe holds for frames to this mote or to broadcast;
 * without (the serial link, which has one peer), for every frame. */
generic module AMHeaderP(bool addressed) @safe() {
  provides interface Packet;
  provides interface AMPacket;
  uses interface ActiveMessageAddress;
}
implementation {
  am_header_t* header(message_t* msg) {
    return (am_header_t*)((uint8_t*)msg->data - sizeof(am_header_t));
  }

  command void Packet.clear(message_t* msg) { memset(msg, 0, sizeof(message_t)); }
  command uint8_t Packet.payloadLength(message_t* msg) { return header(msg)->length; }
  command void Packet.setPayloadLength(message_t* msg, uint8_t len) { header(msg)->length = len; }
  command uint8_t Packet.maxPayloadLength() { return TOSH_DATA_LENGTH; }
  command void* Packet.getPayload(message_t* msg, uint8_t len) {
    return len <= TOSH_DATA_LENGTH ? (void*)msg->data : NULL;
  }

  command am_addr_t AMPacket.address() { return call ActiveMessageAddress.amAddress(); }
  command am_addr_t AMPacket.destination(message_t* m) { return header(m)->dest; }
  command am_addr_t AMPacket.source(message_t* m) { return header(m)->src; }
  command void AMPacket.setDestination(message_t* m, am_addr_t a) { header(m)->dest = a; }
  command void AMPacket.setSource(message_t* m, am_addr_t a) { header(m)->src = a; }
  command bool AMPacket.isForMe(message_t* m) {
    am_addr_t dest = header(m)->dest;
    return !addressed || dest == call AMPacket.address() || dest == AM_BROADCAST_ADDR;
  }
  command am_id_t AMPacket.type(message_t* m) { return header(m)->type; }
  command void AMPacket.setType(message_t* m, am_id_t t) { header(m)->type = t; }
  command am_group_t AMPacket.group(message_t* m) { return header(m)->group; }
  command void AMPacket.setGroup(message_t* m, am_group_t g) { header(m)->group = g; }
  command am_group_t AMPacket.localGroup() { return call ActiveMessageAddress.amGroup(); }

  async event void ActiveMessageAddress.changed() { }
}
