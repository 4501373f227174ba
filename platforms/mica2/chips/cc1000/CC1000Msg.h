#ifndef CC1000MSG_H
#define CC1000MSG_H

#include "message.h"

/* Where the CC1000 stack keeps its header and metadata in a message_t
 * (TEP 111: the header ends where the payload begins). On air the frame is
 * the header's 7 bytes as they lie in memory, then the payload: one
 * contiguous run. */
static inline cc1000_header_t* cc1k_header(message_t* msg) {
  return (cc1000_header_t*)((uint8_t*)msg->data - sizeof(cc1000_header_t));
}

static inline cc1000_metadata_t* cc1k_metadata(message_t* msg) {
  return (cc1000_metadata_t*)msg->metadata;
}

#endif
