#include "AMHeader.h"
#include "Serial.h"

/* Active messages over the serial link (dispatch id 0). As in TinyOS 2.1.2,
 * send writes only the destination, type and length: the source and group
 * stay as the message holds them, so a base station can forward a radio
 * frame to the PC unchanged. An app that wants its own id in a serial
 * report sets it (AMPacket.setSource) or carries it in the payload; a
 * capture file (mote-ID.bin) names the mote it came from. Every received
 * frame is for this mote (no address filtering on the serial link); acks
 * are not offered. */
module SerialActiveMessageP @safe() {
  provides {
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface PacketAcknowledgements;
  }
  uses {
    interface SerialFrame;
    interface Packet;
  }
}
implementation {
  /* AMHeaderP reads this link layer's header as an am_header_t. */
  enum { HEADER_IS_AM_HEADER = 1 / (sizeof(serial_header_t) == sizeof(am_header_t)) };

  message_t rxBuffer;
  message_t* rxMsg;        /* NULL until the first swap: rxBuffer */
  message_t* txMsg;

  serial_header_t* getHeader(message_t* msg) {
    return (serial_header_t*)((uint8_t*)msg->data - sizeof(serial_header_t));
  }

  command error_t AMSend.send[am_id_t id](am_addr_t dest, message_t* msg, uint8_t len) {
    serial_header_t* hdr = getHeader(msg);
    error_t err;
    if (txMsg != NULL)
      return EBUSY;
    if (len > call Packet.maxPayloadLength())
      return ESIZE;
    hdr->dest = dest;
    hdr->length = len;
    hdr->type = id;
    err = call SerialFrame.send(TOS_SERIAL_ACTIVE_MESSAGE_ID, (uint8_t*)hdr,
                                sizeof(serial_header_t) + len);
    if (err == SUCCESS)
      txMsg = msg;
    return err;
  }

  event void SerialFrame.sendDone(error_t error) {
    message_t* msg = txMsg;
    txMsg = NULL;
    if (msg != NULL)
      signal AMSend.sendDone[getHeader(msg)->type](msg, error);
  }

  command error_t AMSend.cancel[am_id_t id](message_t* msg) { return FAIL; }
  command uint8_t AMSend.maxPayloadLength[am_id_t id]() { return call Packet.maxPayloadLength(); }
  command void* AMSend.getPayload[am_id_t id](message_t* m, uint8_t len) {
    return call Packet.getPayload(m, len);
  }

  event void SerialFrame.received(uint8_t dispatch, uint8_t* bytes, uint8_t len) {
    serial_header_t* hdr;
    if (rxMsg == NULL)
      rxMsg = &rxBuffer;
    if (dispatch != TOS_SERIAL_ACTIVE_MESSAGE_ID || len < sizeof(serial_header_t))
      return;
    if (len - sizeof(serial_header_t) > TOSH_DATA_LENGTH)
      return;
    hdr = getHeader(rxMsg);
    memcpy(hdr, bytes, len);
    if (hdr->length != len - sizeof(serial_header_t))
      return;
    rxMsg = signal Receive.receive[hdr->type](rxMsg, rxMsg->data, hdr->length);
  }

  async command error_t PacketAcknowledgements.requestAck(message_t* m) { return FAIL; }
  async command error_t PacketAcknowledgements.noAck(message_t* m) { return SUCCESS; }
  async command bool PacketAcknowledgements.wasAcked(message_t* m) { return FALSE; }

  default event void AMSend.sendDone[am_id_t id](message_t* m, error_t e) { }
  default event message_t* Receive.receive[am_id_t id](message_t* m, void* p, uint8_t len) { return m; }
}
