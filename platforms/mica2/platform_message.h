#ifndef PLATFORM_MESSAGE_H
#define PLATFORM_MESSAGE_H

#include "Serial.h"

/* message_t's unions on a Mica2 (TEP 111): the CC1000 radio's header, footer
 * and metadata beside the serial stack's. Both headers are 7 bytes, so the
 * serial header sits exactly where the radio header does, and
 * sizeof(message_t) = 7 + TOSH_DATA_LENGTH + 2 + 10 = 47 bytes. The field
 * names are the CC1000 stack's, so a radio driver can use them as they are. */

typedef nx_struct cc1000_header {
  nx_am_addr_t dest;
  nx_am_addr_t source;
  nx_uint8_t length;
  nx_am_group_t group;
  nx_am_id_t type;
} cc1000_header_t;

/* The CRC goes on air low byte first, hence little-endian. */
typedef nx_struct cc1000_footer {
  nxle_uint16_t crc;
} cc1000_footer_t;

typedef nx_struct cc1000_metadata {
  nx_int16_t strength_or_preamble;   /* RSSI on receive, LPL preamble on send */
  nx_uint8_t metadataBits;           /* ack and link-quality flags */
  nx_bool timesync;
  nx_uint32_t timestamp;
  nx_uint8_t sendSecurityMode;
  nx_uint8_t receiveSecurityMode;
} cc1000_metadata_t;

typedef union message_header {
  cc1000_header_t cc1k;
  serial_header_t serial;
} message_header_t;

typedef union message_footer {
  cc1000_footer_t cc1k;
} message_footer_t;

typedef union message_metadata {
  cc1000_metadata_t cc1k;
  serial_metadata_t serial;
} message_metadata_t;

#endif
