#ifndef SERIAL_H
#define SERIAL_H

#include "AM.h"

/* TEP 113 framing constants, as TinyOS 2.1.2's serial stack uses them. */
enum {
  HDLC_FLAG_BYTE = 0x7e,
  HDLC_CTLESC_BYTE = 0x7d,
  HDLC_ESC_XOR = 0x20,
};

enum {
  SERIAL_PROTO_ACK = 67,
  SERIAL_PROTO_PACKET_ACK = 68,
  SERIAL_PROTO_PACKET_NOACK = 69,
  SERIAL_PROTO_PACKET_UNKNOWN = 255,
};

enum {
  TOS_SERIAL_ACTIVE_MESSAGE_ID = 0,
  TOS_SERIAL_CC1000_ID = 1,
  TOS_SERIAL_802_15_4_ID = 2,
  TOS_SERIAL_UNKNOWN_ID = 255,
};

enum {
  SERIAL_MTU = 255,
};

typedef nx_struct serial_header {
  nx_am_addr_t dest;
  nx_am_addr_t src;
  nx_uint8_t length;
  nx_am_group_t group;
  nx_am_id_t type;
} serial_header_t;

typedef nx_struct serial_metadata {
  nx_uint8_t ack;
} serial_metadata_t;

#define UQ_SERIALQUEUE_SEND "SerialAMQueueP.Send"

#endif
