#ifndef MESSAGE_H
#define MESSAGE_H

/* TEP 111: the link layers' headers, footers and metadata are unions declared by
 * each platform in platform_message.h; a header ends where data begins. */
#include "platform_message.h"

#ifndef TOSH_DATA_LENGTH
#define TOSH_DATA_LENGTH 28
#endif

typedef nx_struct message_t {
  nx_uint8_t header[sizeof(message_header_t)];
  nx_uint8_t data[TOSH_DATA_LENGTH];
  nx_uint8_t footer[sizeof(message_footer_t)];
  nx_uint8_t metadata[sizeof(message_metadata_t)];
} message_t;

#endif
