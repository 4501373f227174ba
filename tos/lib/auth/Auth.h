#ifndef AUTH_H
#define AUTH_H

/* Authenticated active messages (AuthActiveMessageC): every frame's
 * payload carries a trailer of a 32-bit counter and a 32-bit Chaskey-12 tag
 * (lib/auth/chaskey.h) over its header, payload and counter, under a
 * network key set at build time (AUTH_KEY, 16 bytes). The counter is the
 * sender's boot epoch (kept in EEPROM, one more at every boot) in its high
 * half and a per-boot sequence number in its low half, so it grows across
 * reboots; a receiver takes a frame only if its counter is above the last
 * it took from that sender. */

#include <stdint.h>

#ifndef AUTH_KEY
/* The default network key (change it: make ... KEY=<32 hex digits>). */
#define AUTH_KEY { 0x4c, 0x69, 0x67, 0x68, 0x74, 0x47, 0x72, 0x69, 0x64, 0x20, 0x6e, 0x65, 0x74, 0x6b, 0x65, 0x79 }
#endif
/* Senders a receiver keeps a counter for: node ids 0 .. AUTH_MAX_NODES - 1. */
#ifndef AUTH_MAX_NODES
#define AUTH_MAX_NODES 16
#endif
/* Where the two epoch slots live in the EEPROM. */
#ifndef AUTH_EEPROM_ADDR
#define AUTH_EEPROM_ADDR 0
#endif

enum {
  AUTH_TAG_BYTES = 4,
  AUTH_COUNTER_BYTES = 4,
  AUTH_TRAILER_BYTES = AUTH_COUNTER_BYTES + AUTH_TAG_BYTES,
};

typedef struct auth_epoch_slot {
  uint16_t epoch;
  uint16_t check;     /* epoch ^ AUTH_EPOCH_CHECK: a torn write shows */
} auth_epoch_slot_t;

#define AUTH_EPOCH_CHECK 0xA55Au

#endif
