#ifndef PLATFORM_MESSAGE_H
#define PLATFORM_MESSAGE_H

#include "Serial.h"

/* The simulated radio carries the CC1000's header, footer and metadata sizes,
 * so that message_t, payload limits and airtime match a Mica2 (47 bytes). */
typedef nx_struct tossim_header {
  nx_am_addr_t dest;
  nx_am_addr_t src;
  nx_uint8_t length;
  nx_am_group_t group;
  nx_am_id_t type;
} tossim_header_t;

typedef nx_struct tossim_footer {
  nxle_uint16_t crc;
} tossim_footer_t;

typedef nx_struct tossim_metadata {
  nx_int16_t strength;
  nx_uint8_t ack;
  nx_uint8_t reserved[7];
} tossim_metadata_t;

typedef union message_header {
  tossim_header_t radio;
  serial_header_t serial;
} message_header_t;

typedef union message_footer {
  tossim_footer_t radio;
} message_footer_t;

typedef union message_metadata {
  tossim_metadata_t radio;
  serial_metadata_t serial;
} message_metadata_t;

#endif
