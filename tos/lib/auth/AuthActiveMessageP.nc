#include "Auth.h"
#include "chaskey.c"

/* The network key, the same for every mote of a build (KEY=... at make
 * time; an install with another KEY builds again). */
static const uint8_t auth_network_key[16] = AUTH_KEY;

module AuthActiveMessageP @safe() {
  provides {
    interface Init;
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface Receive as Snoop[am_id_t id];
    interface Packet;
    interface AuthStats;
  }
  uses {
    interface AMSend as SubSend[am_id_t id];
    interface Receive as SubReceive[am_id_t id];
    interface Receive as SubSnoop[am_id_t id];
    interface Packet as SubPacket;
    interface AMPacket;
    interface InternalFlash;
  }
}
implementation {
  auth_chaskey_key_t expanded;     /* auth_network_key and its subkeys */
  uint16_t epoch;
  uint16_t sequence;
  uint32_t lastFrom[AUTH_MAX_NODES];
  uint32_t forgedCount, replayedCount;

  /* Of the two slots, the valid one with the higher epoch; the other is
   * the one to write next. */
  uint16_t readEpoch(uint8_t* older) {
    auth_epoch_slot_t s[2];
    bool valid[2];
    uint8_t i;
    if (call InternalFlash.read((void*)AUTH_EEPROM_ADDR, s, sizeof s) != SUCCESS)
      return 0;
    for (i = 0; i < 2; i++)
      valid[i] = (s[i].epoch ^ AUTH_EPOCH_CHECK) == s[i].check;
    if (valid[0] && (!valid[1] || s[0].epoch >= s[1].epoch)) {
      *older = 1;
      return s[0].epoch;
    }
    *older = 0;
    return valid[1] ? s[1].epoch : 0;
  }

  /* A new epoch, written before any frame uses it: a write torn by a reset
   * leaves the other slot, and the next boot writes the same epoch again,
   * which no frame has carried yet. */
  void nextEpoch() {
    auth_epoch_slot_t s;
    uint8_t older;
    s.epoch = readEpoch(&older) + 1;
    s.check = s.epoch ^ AUTH_EPOCH_CHECK;
    call InternalFlash.write((void*)(AUTH_EEPROM_ADDR + older * sizeof s), &s, sizeof s);
    epoch = s.epoch;
    sequence = 0;
  }

  command error_t Init.init() {
    auth_chaskey_init(&expanded, auth_network_key);
    nextEpoch();
    return SUCCESS;
  }

  /* The first block the tag covers: the header as the receiver will see
   * it, the payload length and the counter. */
  void headBlock(uint8_t* b, am_addr_t dest, am_addr_t src, am_id_t type, am_group_t group, uint8_t len,
                 uint32_t counter) {
    memset(b, 0, 16);
    b[0] = (uint8_t)dest;
    b[1] = (uint8_t)(dest >> 8);
    b[2] = (uint8_t)src;
    b[3] = (uint8_t)(src >> 8);
    b[4] = type;
    b[5] = group;
    b[6] = len;
    b[7] = (uint8_t)counter;
    b[8] = (uint8_t)(counter >> 8);
    b[9] = (uint8_t)(counter >> 16);
    b[10] = (uint8_t)(counter >> 24);
  }

  command error_t AMSend.send[am_id_t id](am_addr_t dest, message_t* msg, uint8_t len) {
    uint8_t head[16];
    uint8_t* p;
    uint32_t counter;
    if (len > call Packet.maxPayloadLength())
      return ESIZE;
    p = call SubPacket.getPayload(msg, len + AUTH_TRAILER_BYTES);
    if (p == NULL)
      return ESIZE;
    if (sequence == 0xFFFF)
      nextEpoch();
    counter = (uint32_t)epoch << 16 | ++sequence;
    p[len] = (uint8_t)counter;
    p[len + 1] = (uint8_t)(counter >> 8);
    p[len + 2] = (uint8_t)(counter >> 16);
    p[len + 3] = (uint8_t)(counter >> 24);
    headBlock(head, dest, call AMPacket.address(), id, call AMPacket.localGroup(), len, counter);
    auth_chaskey_tag(&expanded, head, p, len, p + len + AUTH_COUNTER_BYTES, AUTH_TAG_BYTES);
    return call SubSend.send[id](dest, msg, len + AUTH_TRAILER_BYTES);
  }

  command error_t AMSend.cancel[am_id_t id](message_t* msg) { return call SubSend.cancel[id](msg); }

  event void SubSend.sendDone[am_id_t id](message_t* msg, error_t err) {
    signal AMSend.sendDone[id](msg, err);
  }

  command uint8_t AMSend.maxPayloadLength[am_id_t id]() { return call Packet.maxPayloadLength(); }

  command void* AMSend.getPayload[am_id_t id](message_t* msg, uint8_t len) {
    return call Packet.getPayload(msg, len);
  }

  /* The payload length of an authentic frame, or -1 (and counted) for a
   * forgery or a replay. */
  int16_t check(message_t* msg, am_id_t id, uint8_t* p, uint8_t len) {
    uint8_t head[16], tag[AUTH_TAG_BYTES], i, diff = 0, body;
    am_addr_t src = call AMPacket.source(msg);
    uint32_t counter;
    if (len < AUTH_TRAILER_BYTES || src >= AUTH_MAX_NODES) {
      forgedCount++;
      return -1;
    }
    body = len - AUTH_TRAILER_BYTES;
    counter = (uint32_t)p[body] | (uint32_t)p[body + 1] << 8 | (uint32_t)p[body + 2] << 16 |
              (uint32_t)p[body + 3] << 24;
    headBlock(head, call AMPacket.destination(msg), src, id, call AMPacket.group(msg), body, counter);
    auth_chaskey_tag(&expanded, head, p, body, tag, AUTH_TAG_BYTES);
    for (i = 0; i < AUTH_TAG_BYTES; i++)
      diff |= tag[i] ^ p[body + AUTH_COUNTER_BYTES + i];
    if (diff) {
      forgedCount++;
      return -1;
    }
    /* A frame in this mote's own name can only be one of its own, sent
     * again by someone else. */
    if (counter <= lastFrom[src] || src == call AMPacket.address()) {
      replayedCount++;
      return -1;
    }
    lastFrom[src] = counter;
    return body;
  }

  event message_t* SubReceive.receive[am_id_t id](message_t* msg, void* payload, uint8_t len) {
    int16_t body = check(msg, id, payload, len);
    return body < 0 ? msg : signal Receive.receive[id](msg, payload, (uint8_t)body);
  }

  event message_t* SubSnoop.receive[am_id_t id](message_t* msg, void* payload, uint8_t len) {
    int16_t body = check(msg, id, payload, len);
    return body < 0 ? msg : signal Snoop.receive[id](msg, payload, (uint8_t)body);
  }

  command void Packet.clear(message_t* msg) { call SubPacket.clear(msg); }

  command uint8_t Packet.payloadLength(message_t* msg) {
    uint8_t n = call SubPacket.payloadLength(msg);
    return n < AUTH_TRAILER_BYTES ? 0 : n - AUTH_TRAILER_BYTES;
  }

  command void Packet.setPayloadLength(message_t* msg, uint8_t len) {
    call SubPacket.setPayloadLength(msg, len + AUTH_TRAILER_BYTES);
  }

  command uint8_t Packet.maxPayloadLength() { return call SubPacket.maxPayloadLength() - AUTH_TRAILER_BYTES; }

  command void* Packet.getPayload(message_t* msg, uint8_t len) {
    if (len > call Packet.maxPayloadLength())
      return NULL;
    return call SubPacket.getPayload(msg, len + AUTH_TRAILER_BYTES);
  }

  command uint32_t AuthStats.forged() { return forgedCount; }
  command uint32_t AuthStats.replayed() { return replayedCount; }

  default event message_t* Receive.receive[am_id_t id](message_t* msg, void* payload, uint8_t len) { return msg; }
  default event message_t* Snoop.receive[am_id_t id](message_t* msg, void* payload, uint8_t len) { return msg; }
  default event void AMSend.sendDone[am_id_t id](message_t* msg, error_t err) { }
}
