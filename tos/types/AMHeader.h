#ifndef AM_HEADER_H
#define AM_HEADER_H

#include "AM.h"

/* The active-message header as every link layer of this OS lays it out (the
 * CC1000's, the simulated radio's, the serial stack's): 7 bytes, big-endian,
 * ending where the payload begins (TEP 111). Each link layer keeps its own
 * header type for its own use; AMHeaderP reads and writes them all through
 * this one. */
typedef nx_struct am_header {
  nx_am_addr_t dest;
  nx_am_addr_t src;
  nx_uint8_t length;
  nx_am_group_t group;
  nx_am_id_t type;
} am_header_t;

#endif
