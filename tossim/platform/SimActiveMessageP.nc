#include "AMHeader.h"
#include "sim_radio.h"
#include "sim_energy.h"
#include "../../platforms/mica2/chips/cc1000/CC1000Const.h"

/* The AM layer over the simulator's packet radio. Receive gets frames for
 * this mote or for broadcast, Snoop the rest; like the CC1000 stack, the group
 * is stamped on send and not filtered on receive. Its energy is the CC1000's:
 * a start passes through the chip's crystal and bias steps (CC1000Const.h's
 * settling times) before it listens, and it transmits at the PA_POW the
 * Mica2 build would (CC1K_DEF_RFPOWER or the preset's). */
module SimActiveMessageP @safe() {
  provides {
    interface Init;
    interface SplitControl;
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface Receive as Snoop[am_id_t id];
    interface PacketAcknowledgements;
  }
  uses interface Packet;
  uses interface AMPacket;
}
implementation {
  /* AMHeaderP reads this link layer's header as an am_header_t. */
  enum { HEADER_IS_AM_HEADER = 1 / (sizeof(tossim_header_t) == sizeof(am_header_t)) };

  enum { S_OFF, S_CRYSTAL, S_BIAS, S_ON, S_STOPPING };

  uint8_t state;
  message_t rxBuffer;
  message_t* rxMsg;
  message_t* txMsg;
  sim_event_t controlEvent;

  tossim_header_t* getHeader(message_t* msg) {
    return (tossim_header_t*)((uint8_t*)msg->data - sizeof(tossim_header_t));
  }

  tossim_metadata_t* getMetadata(message_t* msg) {
    return (tossim_metadata_t*)msg->metadata;
  }

  void radioReceived(const uint8_t* frame, uint8_t len, int8_t strength) {
    message_t* msg = rxMsg;
    tossim_header_t* hdr = getHeader(msg);
    uint8_t payloadLen;

    if (len < sizeof(tossim_header_t) || state != S_ON)
      return;
    payloadLen = len - sizeof(tossim_header_t);
    if (payloadLen > TOSH_DATA_LENGTH || ((const tossim_header_t*)frame)->length != payloadLen)
      return;   /* a CC1000 receiver drops a length above the MTU */
    sim_radio_taken();
    memcpy(hdr, frame, len);
    getMetadata(msg)->strength = strength;
    getMetadata(msg)->ack = 0;
    if (call AMPacket.isForMe(msg))
      rxMsg = signal Receive.receive[hdr->type](msg, msg->data, payloadLen);
    else
      rxMsg = signal Snoop.receive[hdr->type](msg, msg->data, payloadLen);
  }

  void sendDone(error_t error) {
    message_t* msg = txMsg;
    if (msg == NULL)
      return;
    txMsg = NULL;
    signal AMSend.sendDone[getHeader(msg)->type](msg, error);
  }

  void radioSendDone(int error, int acked) {
    if (txMsg != NULL)
      getMetadata(txMsg)->ack = acked ? 1 : 0;
    sendDone(error ? FAIL : SUCCESS);
  }

  task void cancelDone() { sendDone(ECANCEL); }

  sim_time_t microseconds(uint32_t us) { return (sim_time_t)us * (SIM_TICKS_PER_SEC / 1000000); }

  void controlDone(sim_event_t* e) {
    if (state == S_CRYSTAL) {
      state = S_BIAS;
      sim_energy_radio(TOS_NODE_ID, SIM_RADIO_BIAS);
      sim_queue_insert(&controlEvent, sim_time() + microseconds(CC1K_BIAS_SETTLE_US));
    } else if (state == S_BIAS) {
      state = S_ON;
      sim_radio_listen(1);
      signal SplitControl.startDone(SUCCESS);
    } else if (state == S_STOPPING) {
      state = S_OFF;
      sim_radio_listen(0);
      signal SplitControl.stopDone(SUCCESS);
    }
  }

  command error_t Init.init() {
    rxMsg = &rxBuffer;
    txMsg = NULL;
    state = S_OFF;
    sim_event_init(&controlEvent, SIM_EV_RADIO_CONTROL, controlDone);
    sim_radio_register(radioReceived, radioSendDone);
    sim_energy_tx_power(TOS_NODE_ID, cc1k_default_power());
    return SUCCESS;
  }

  command error_t SplitControl.start() {
    if (state == S_ON)
      return EALREADY;
    if (state != S_OFF)
      return EBUSY;
    state = S_CRYSTAL;
    sim_energy_radio(TOS_NODE_ID, SIM_RADIO_CRYSTAL);
    sim_queue_insert(&controlEvent, sim_time() + microseconds(CC1K_CORE_SETTLE_US));
    return SUCCESS;
  }

  command error_t SplitControl.stop() {
    if (state == S_OFF)
      return EALREADY;
    if (state != S_ON || txMsg != NULL)
      return EBUSY;
    state = S_STOPPING;
    sim_queue_insert(&controlEvent, sim_time());
    return SUCCESS;
  }

  command error_t AMSend.send[am_id_t id](am_addr_t addr, message_t* msg, uint8_t len) {
    tossim_header_t* hdr = getHeader(msg);
    if (state != S_ON)
      return EOFF;
    if (txMsg != NULL)
      return EBUSY;
    if (len > call Packet.maxPayloadLength())
      return ESIZE;
    hdr->dest = addr;
    hdr->src = call AMPacket.address();
    hdr->length = len;
    hdr->group = call AMPacket.localGroup();
    hdr->type = id;
    getMetadata(msg)->ack = 0;
    if (sim_radio_send((const uint8_t*)hdr, sizeof(tossim_header_t) + len, addr) != 0)
      return FAIL;
    txMsg = msg;
    return SUCCESS;
  }

  /* Only a frame still in backoff can be taken back; its sendDone, with
   * ECANCEL, comes from a task as TEP 116 asks. */
  command error_t AMSend.cancel[am_id_t id](message_t* msg) {
    if (msg != txMsg || sim_radio_cancel() != 0)
      return FAIL;
    post cancelDone();
    return SUCCESS;
  }

  command uint8_t AMSend.maxPayloadLength[am_id_t id]() { return call Packet.maxPayloadLength(); }
  command void* AMSend.getPayload[am_id_t id](message_t* m, uint8_t len) {
    return call Packet.getPayload(m, len);
  }

  /* The CC1000 link layer acknowledges every unicast frame. */
  async command error_t PacketAcknowledgements.requestAck(message_t* m) { return SUCCESS; }
  async command error_t PacketAcknowledgements.noAck(message_t* m) { return FAIL; }
  async command bool PacketAcknowledgements.wasAcked(message_t* m) { return getMetadata(m)->ack; }

  default event message_t* Receive.receive[am_id_t id](message_t* m, void* p, uint8_t len) { return m; }
  default event message_t* Snoop.receive[am_id_t id](message_t* m, void* p, uint8_t len) { return m; }
  default event void AMSend.sendDone[am_id_t id](message_t* m, error_t e) { }
  default event void SplitControl.startDone(error_t e) { }
  default event void SplitControl.stopDone(error_t e) { }
}
