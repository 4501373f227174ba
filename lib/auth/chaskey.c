#include "chaskey.h"

#include <string.h>

/* Rotations as an 8-bit core does them cheaply: whole bytes (8, 16) are
 * register moves, and what is left is done a bit at a time; avr-gcc would
 * turn (x << 5) | (x >> 27) into a 27-step shift loop. */
static inline uint32_t rotl1(uint32_t x) { return (x << 1) | (x >> 31); }
static inline uint32_t rotr1(uint32_t x) { return (x >> 1) | (x << 31); }
static inline uint32_t rotl8(uint32_t x) { return (x << 8) | (x >> 24); }
static inline uint32_t rotl16(uint32_t x) { return (x << 16) | (x >> 16); }
static inline uint32_t rotl5(uint32_t x) { return rotl1(rotl1(rotl1(rotl1(rotl1(x))))); }
static inline uint32_t rotl7(uint32_t x) { return rotr1(rotl8(x)); }
static inline uint32_t rotl13(uint32_t x) { return rotr1(rotr1(rotr1(rotl16(x)))); }

/* Four words in registers, and optimized for speed even in a -Os image:
 * at -Os avr-gcc shifts 32-bit words one bit per loop pass, which makes a
 * MAC ten times slower. */
static void permute(uint32_t v[4]) __attribute__((optimize("O2")));
static void permute(uint32_t v[4])
{
  uint32_t v0 = v[0], v1 = v[1], v2 = v[2], v3 = v[3];
  uint8_t r;
  for (r = 0; r < 12; r++) {
    v0 += v1; v1 = rotl5(v1);  v1 ^= v0; v0 = rotl16(v0);
    v2 += v3; v3 = rotl8(v3);  v3 ^= v2;
    v0 += v3; v3 = rotl13(v3); v3 ^= v0;
    v2 += v1; v1 = rotl7(v1);  v1 ^= v2; v2 = rotl16(v2);
  }
  v[0] = v0;
  v[1] = v1;
  v[2] = v2;
  v[3] = v3;
}

/* Doubling in GF(2^128) with the polynomial x^128 + x^7 + x^2 + x + 1. */
static void times_two(uint32_t out[4], const uint32_t in[4])
{
  out[0] = (in[0] << 1) ^ ((in[3] >> 31) ? 0x87u : 0u);
  out[1] = (in[1] << 1) | (in[0] >> 31);
  out[2] = (in[2] << 1) | (in[1] >> 31);
  out[3] = (in[3] << 1) | (in[2] >> 31);
}

static uint32_t load32(const uint8_t *p)
{
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

void auth_chaskey_init(auth_chaskey_key_t *key, const uint8_t bytes[16])
{
  uint8_t i;
  for (i = 0; i < 4; i++)
    key->k[i] = load32(bytes + 4 * i);
  times_two(key->k1, key->k);
  times_two(key->k2, key->k1);
}

static void absorb(uint32_t v[4], const uint8_t block[16])
{
  uint8_t i;
  for (i = 0; i < 4; i++)
    v[i] ^= load32(block + 4 * i);
}

/* Goes on from state v with the rest of a message, m (len bytes, at least
 * one unless the whole message is empty): every block but the last is
 * absorbed and permuted; the last, padded with 0x01 and zeros when short,
 * is whitened with k1 (whole) or k2 (padded) before and after the final
 * permutation. */
static void finish(const auth_chaskey_key_t *key, uint32_t v[4], const uint8_t *m, uint16_t len,
                   uint8_t *tag, uint8_t taglen)
{
  uint8_t block[16], i;
  const uint32_t *l;
  while (len > 16) {
    absorb(v, m);
    permute(v);
    m += 16;
    len -= 16;
  }
  if (len == 16) {
    l = key->k1;
    memcpy(block, m, 16);
  } else {
    l = key->k2;
    memcpy(block, m, len);
    block[len] = 0x01;
    memset(block + len + 1, 0, 15 - len);
  }
  absorb(v, block);
  for (i = 0; i < 4; i++)
    v[i] ^= l[i];
  permute(v);
  for (i = 0; i < 4; i++)
    v[i] ^= l[i];
  for (i = 0; i < taglen && i < 16; i++)
    tag[i] = (uint8_t)(v[i / 4] >> (8 * (i % 4)));
}

static void tag_of(const auth_chaskey_key_t *key, const uint8_t head[16], const uint8_t *rest,
                   uint8_t restlen, uint8_t *tag, uint8_t taglen)
{
  uint32_t v[4];
  memcpy(v, key->k, sizeof v);
  if (restlen == 0) {
    finish(key, v, head, 16, tag, taglen);     /* the head is the last block */
    return;
  }
  absorb(v, head);
  permute(v);
  finish(key, v, rest, restlen, tag, taglen);
}

#ifdef TOSSIM
/* In the simulator one process runs every mote, and each receiver of a
 * frame computes again, from the same key and bytes, the tag its sender
 * computed: a fifth of a light-grid run's time went to these repeats. The
 * last few tags are remembered, shared by the motes (a plain C static, not
 * a module variable). A tag is a function of its inputs, and the CPU time a
 * mote is charged comes from the chip's handler tables, not from this
 * work, so nothing a run reports changes. */
enum { TAG_MEMO_ENTRIES = 8 };

static struct {
  uint32_t k[4];
  uint8_t head[16], rest[255], restlen, tag[16], used;
} tag_memo[TAG_MEMO_ENTRIES];
static uint8_t tag_memo_next;

void auth_chaskey_tag(const auth_chaskey_key_t *key, const uint8_t head[16], const uint8_t *rest,
                      uint8_t restlen, uint8_t *tag, uint8_t taglen)
{
  uint8_t i, n = taglen < 16 ? taglen : 16;
  for (i = 0; i < TAG_MEMO_ENTRIES; i++) {
    if (tag_memo[i].used && tag_memo[i].restlen == restlen && memcmp(tag_memo[i].head, head, 16) == 0 &&
        memcmp(tag_memo[i].rest, rest, restlen) == 0 && memcmp(tag_memo[i].k, key->k, sizeof key->k) == 0) {
      memcpy(tag, tag_memo[i].tag, n);
      return;
    }
  }
  i = tag_memo_next;
  tag_memo_next = (uint8_t)((i + 1) % TAG_MEMO_ENTRIES);
  memcpy(tag_memo[i].k, key->k, sizeof key->k);
  memcpy(tag_memo[i].head, head, 16);
  memcpy(tag_memo[i].rest, rest, restlen);
  tag_memo[i].restlen = restlen;
  tag_of(key, head, rest, restlen, tag_memo[i].tag, 16);
  tag_memo[i].used = 1;
  memcpy(tag, tag_memo[i].tag, n);
}
#else
void auth_chaskey_tag(const auth_chaskey_key_t *key, const uint8_t head[16], const uint8_t *rest,
                      uint8_t restlen, uint8_t *tag, uint8_t taglen)
{
  tag_of(key, head, rest, restlen, tag, taglen);
}
#endif

void auth_chaskey(const auth_chaskey_key_t *key, const uint8_t *m, uint16_t len, uint8_t *tag, uint8_t taglen)
{
  uint32_t v[4];
  memcpy(v, key->k, sizeof v);
  finish(key, v, m, len, tag, taglen);
}
