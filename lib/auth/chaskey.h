#ifndef AUTH_CHASKEY_H
#define AUTH_CHASKEY_H

/* Chaskey-12, the MAC of Mouha et al. for 32-bit-and-smaller
 * microcontrollers: a 128-bit key, 16-byte blocks through an ARX
 * permutation of four 32-bit words (12 rounds), the last block whitened
 * with a subkey derived from the key. Chosen for the Mica2 over an
 * XTEA CBC-MAC and SipHash-2-4 by cycles measured on the ATmega128
 * (tests/c/avr/mac_bench.c, timed by `scripts/lightgrid bench auth`).
 *
 * Byte order is fixed (words are little-endian in memory), so the PC and
 * the AVR compute the same tag. Plain C: no nesC. */

#include <stdint.h>

typedef struct {
  uint32_t k[4], k1[4], k2[4];   /* the key and its two subkeys */
} auth_chaskey_key_t;

/* The key from its 16 bytes, and the subkeys. */
void auth_chaskey_init(auth_chaskey_key_t *key, const uint8_t bytes[16]);

/* The first `taglen` (at most 16) bytes of the tag of the message made of
 * `head` (16 bytes) followed by `rest` (`restlen` bytes). */
void auth_chaskey_tag(const auth_chaskey_key_t *key, const uint8_t head[16], const uint8_t *rest,
                      uint8_t restlen, uint8_t *tag, uint8_t taglen);

/* The tag of a contiguous message, as the algorithm's test vectors give it. */
void auth_chaskey(const auth_chaskey_key_t *key, const uint8_t *m, uint16_t len, uint8_t *tag, uint8_t taglen);

#endif
