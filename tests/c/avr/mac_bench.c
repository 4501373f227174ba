/* The MAC candidates for neighbour-message authentication, timed on the
 * ATmega128: each build (-DMAC_CHASKEY, -DMAC_XTEA, -DMAC_SIPHASH, or
 * none: the loop alone) tags a 16-byte header block and a 24-byte
 * payload REPS times, then halts (sleep with interrupts off), so that
 * mica2-run's cycle count, less the empty build's, is REPS MACs.
 * `scripts/lightgrid bench auth` (tools/drl/authbench.py) builds each and
 * prints cycles per MAC and code bytes.
 * Chaskey-12 is lib/auth/chaskey.c itself; the other two are written
 * here only to be measured. */
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <string.h>

#define REPS 100

static volatile uint8_t sink;
static uint8_t msg[40];
static const uint8_t key_bytes[16] = { 0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77,
                                       0x88, 0x99, 0xaa, 0xbb, 0xcc, 0xdd, 0xee, 0xff };

#if defined(MAC_CHASKEY)
#include "chaskey.h"
static auth_chaskey_key_t key;
static void setup(void) { auth_chaskey_init(&key, key_bytes); }
static void tag(uint8_t out[4]) { auth_chaskey_tag(&key, msg, msg + 16, 24, out, 4); }

#elif defined(MAC_XTEA)
/* XTEA (64 Feistel rounds) in CBC-MAC over 8-byte blocks, the length in
 * the first block so that messages of different lengths do not collide. */
static uint32_t key[4];
/* Shifts written out one bit at a time, as for Chaskey's rotations: at -Os
 * avr-gcc would loop. */
static inline uint32_t shl4(uint32_t x) { x <<= 1; x <<= 1; x <<= 1; return x << 1; }
static inline uint32_t shr5(uint32_t x) { x >>= 1; x >>= 1; x >>= 1; x >>= 1; return x >> 1; }
static void encipher(uint32_t v[2]) __attribute__((optimize("O2")));
static void encipher(uint32_t v[2])
{
  uint32_t v0 = v[0], v1 = v[1], sum = 0;
  uint8_t i;
  for (i = 0; i < 32; i++) {
    v0 += ((shl4(v1) ^ shr5(v1)) + v1) ^ (sum + key[sum & 3]);
    sum += 0x9E3779B9u;
    v1 += ((shl4(v0) ^ shr5(v0)) + v0) ^ (sum + key[(sum >> 11) & 3]);
  }
  v[0] = v0;
  v[1] = v1;
}
static void setup(void) { memcpy(key, key_bytes, 16); }
static void tag(uint8_t out[4])
{
  uint32_t v[2] = { sizeof msg, 0 }, w[2];
  uint8_t i;
  encipher(v);
  for (i = 0; i < sizeof msg; i += 8) {
    memcpy(w, msg + i, 8);
    v[0] ^= w[0];
    v[1] ^= w[1];
    encipher(v);
  }
  memcpy(out, v, 4);
}

#elif defined(MAC_SIPHASH)
/* SipHash-2-4: 64-bit ARX words, two rounds per 8-byte word, four to end. */
static uint64_t k0, k1;
/* (The byte-then-bit rotations that help Chaskey make avr-gcc's 64-bit
 * code slower here: 32,600 cycles against 14,400.) */
static uint64_t rotl64(uint64_t x, uint8_t b) { return (x << b) | (x >> (64 - b)); }
#define SIPROUND                                                                      \
  do {                                                                                \
    v0 += v1; v1 = rotl64(v1, 13); v1 ^= v0; v0 = rotl64(v0, 32);                     \
    v2 += v3; v3 = rotl64(v3, 16); v3 ^= v2;                                          \
    v0 += v3; v3 = rotl64(v3, 21); v3 ^= v0;                                          \
    v2 += v1; v1 = rotl64(v1, 17); v1 ^= v2; v2 = rotl64(v2, 32);                     \
  } while (0)
static void setup(void) { memcpy(&k0, key_bytes, 8); memcpy(&k1, key_bytes + 8, 8); }
static void tag(uint8_t out[4])
{
  uint64_t v0 = k0 ^ 0x736f6d6570736575ULL, v1 = k1 ^ 0x646f72616e646f6dULL;
  uint64_t v2 = k0 ^ 0x6c7967656e657261ULL, v3 = k1 ^ 0x7465646279746573ULL, m;
  uint8_t i;
  for (i = 0; i < sizeof msg; i += 8) {
    memcpy(&m, msg + i, 8);
    v3 ^= m; SIPROUND; SIPROUND; v0 ^= m;
  }
  m = (uint64_t)sizeof msg << 56;
  v3 ^= m; SIPROUND; SIPROUND; v0 ^= m;
  v2 ^= 0xff; SIPROUND; SIPROUND; SIPROUND; SIPROUND;
  m = v0 ^ v1 ^ v2 ^ v3;
  memcpy(out, &m, 4);
}

#else
static void setup(void) { }
static void tag(uint8_t out[4]) { out[0] = msg[0]; }
#endif

int main(void)
{
  uint8_t out[4], r;
  for (r = 0; r < sizeof msg; r++)
    msg[r] = r;
  setup();
  for (r = 0; r < REPS; r++) {
    msg[0] = r;
    tag(out);
    sink = out[0];
  }
  cli();
  sleep_enable();
  sleep_cpu();
  return 0;
}
