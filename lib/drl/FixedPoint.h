/* Fixed-point arithmetic shared by the learners (algorithms.md section 1).
 *
 * Q-values, rewards and state values are int16_t in Q(15-F).F, real value =
 * stored / 2^F, with F fixed per build by whoever chooses the problem (F may be
 * 0). Intermediates are int32_t and results saturate when stored, so an
 * overflow clamps instead of wrapping. Discount factors and other fractions in
 * [0, 1) are uint16_t in Q0.16 (gamma 0.9 = 58982).
 *
 * Plain C99, static inline, no floating point, no 64-bit arithmetic and no
 * library calls beyond avr-gcc's own 32-bit multiply helpers, so the same file
 * serves nesC modules on the mote and the host simulator.
 *
 * Signed numbers: int16_t/int32_t are two's complement by definition of the
 * exact-width types, so ~x == -x - 1 and converting a negative value to the
 * unsigned type of the same width is defined (modulo 2^N). The helpers below
 * use only those facts; they never right-shift a negative number (that is
 * implementation-defined in C, although gcc and avr-gcc shift arithmetically)
 * and never left-shift one (undefined).
 */
#ifndef DRL_FIXED_POINT_H
#define DRL_FIXED_POINT_H

#include <stdint.h>

#define FIX16_MAX 32767
#define FIX16_MIN (-32767)
/* Never produced by the arithmetic below (it saturates to FIX16_MIN), so an
 * optimistic learner can use it to mark "not visited yet" / minus infinity. */
#define FIX16_UNVISITED (-32767 - 1) /* -32768, spelled so that it is an int16 constant */

/* Symmetric range: keeping -32768 out means negating a stored value never
 * overflows and the sentinel above stays unambiguous. */
static inline int16_t fix_sat16(int32_t x)
{
  if (x > FIX16_MAX)
    return FIX16_MAX;
  if (x < FIX16_MIN)
    return FIX16_MIN;
  return (int16_t)x;
}

/* a + b clamped to [INT32_MIN, INT32_MAX]; tests the headroom first because a
 * signed overflow is undefined behaviour, not a wrap. */
static inline int32_t fix_add32_sat(int32_t a, int32_t b)
{
  if (b > 0 && a > INT32_MAX - b)
    return INT32_MAX;
  if (b < 0 && a < INT32_MIN - b)
    return INT32_MIN;
  return a + b;
}

/* floor(x / 2^k), k <= 31. For x < 0, ~x = -x - 1 >= 0 and
 * floor(x / 2^k) = ~(floor(~x / 2^k)), so only a non-negative value is shifted. */
static inline int32_t fix_rshift_floor(int32_t x, uint8_t k)
{
  if (x >= 0)
    return x >> k;
  return ~((~x) >> k);
}

/* x / 2^k rounded to nearest, ties away from zero (so -x rounds to exactly
 * minus what x rounds to: positive and negative TD errors move Q alike), k <= 31.
 * Works on the magnitude in uint32_t: |INT32_MIN| = 2^31 fits there, and
 * ((m >> (k-1)) + 1) >> 1 adds the half without the overflow that m + 2^(k-1)
 * could have. */
static inline int32_t fix_rshift_round(int32_t x, uint8_t k)
{
  uint32_t m;
  if (k == 0)
    return x;
  m = x < 0 ? 0u - (uint32_t)x : (uint32_t)x;
  m = ((m >> (k - 1)) + 1) >> 1;
  return x < 0 ? -(int32_t)m : (int32_t)m;
}

/* |x| * g16 can need 48 bits. Splitting |x| = h * 2^16 + l gives two partial
 * products of 16 x 16 bits that each fit in 32, and
 * |x| * g16 / 2^16 = h * g16 + l * g16 / 2^16, where only the second term has
 * a fraction, so it alone is rounded (add = 2^15) or ceiled (add = 2^16 - 1). */
static inline uint32_t fix_mul_q16_mag(uint32_t m, uint16_t g16, uint16_t add)
{
  uint32_t lo = (uint32_t)(uint16_t)m * g16;
  /* lo <= (2^16 - 1)^2, so adding at most 2^16 - 1 cannot overflow. */
  return (uint32_t)(uint16_t)(m >> 16) * g16 + ((lo + add) >> 16);
}

/* x * g16 / 2^16 rounded to nearest, ties away from zero. Callers keep
 * |x| <= 2^17, but the split above is exact for any int32_t x (the result is
 * smaller in magnitude than x, so it always fits). */
static inline int32_t fix_mul_q16(int32_t x, uint16_t g16)
{
  uint32_t m = fix_mul_q16_mag(x < 0 ? 0u - (uint32_t)x : (uint32_t)x, g16, 0x8000u);
  return x < 0 ? -(int32_t)m : (int32_t)m;
}

/* floor(x * g16 / 2^16): never above the exact product, for learners whose
 * estimates must not creep upwards through rounding. The floor of a negative
 * product is minus the ceiling of its magnitude. */
static inline int32_t fix_mul_q16_floor(int32_t x, uint16_t g16)
{
  uint32_t m = fix_mul_q16_mag(x < 0 ? 0u - (uint32_t)x : (uint32_t)x, g16,
                               x < 0 ? 0xFFFFu : 0u);
  return x < 0 ? -(int32_t)m : (int32_t)m;
}

/* r * 2^frac saturated to int16, e.g. an integer reward into Q(15-F).F with
 * frac = F; a negative frac divides and rounds to nearest (ties away from 0).
 * frac is usually a build constant, so after inlining only one branch is left. */
static inline int16_t fix_from_int(int32_t r, int8_t frac)
{
  if (frac >= 0) {
    /* Anything of magnitude >= 2^15 saturates for every frac >= 0, so clamping
     * there first keeps the product within 2^30 for frac <= 15; from 16 on
     * every non-zero r saturates. */
    if (r > (int32_t)FIX16_MAX + 1)
      r = (int32_t)FIX16_MAX + 1;
    else if (r < (int32_t)FIX16_UNVISITED)
      r = FIX16_UNVISITED;
    if (frac > 15)
      return r > 0 ? FIX16_MAX : (r < 0 ? FIX16_MIN : 0);
    return fix_sat16(r * ((int32_t)1 << frac));
  }
  /* |r| / 2^32 <= 1/2: 0, except the tie INT32_MIN / 2^32, which is -1. */
  if (frac < -31)
    return (frac == -32 && r == INT32_MIN) ? -1 : 0;
  return fix_sat16(fix_rshift_round(r, (uint8_t)-frac));
}

/* Watkins' update Q <- Q + alpha (r + gamma max_next - Q), alpha = 2^-alpha_shift
 * (alpha_shift <= 31). gamma * max_next and the alpha step are each rounded to
 * nearest, so one update is off by at most 1/2 LSB plus alpha/2 LSB.
 * |delta| < 2^17, so int32_t has room to spare; only the store saturates.
 *
 * Dead zone: a step of delta / 2^k rounded to nearest is 0 whenever
 * |delta| < 2^(k-1) LSB, so Q stops moving while still up to 2^(k-1) - 1 LSB
 * away from its target (with alpha = 1/16: 7 LSB). A learner that needs to get
 * closer than that uses fix_q_update_stochastic, more fractional bits, or a
 * larger alpha. q and max_next are taken at face value: FIX16_UNVISITED is
 * not special here. */
static inline int16_t fix_q_update(int16_t q, int16_t reward, int16_t max_next,
                                   uint16_t gamma16, uint8_t alpha_shift)
{
  int32_t delta = (int32_t)reward + fix_mul_q16(max_next, gamma16) - q;
  return fix_sat16((int32_t)q + fix_rshift_round(delta, alpha_shift));
}

/* The same update with stochastic rounding of the alpha step: adding a uniform
 * u in [0, 2^k - 1] before a floor shift gives floor(delta / 2^k) + 1 with
 * probability frac(delta / 2^k), so the expected step is exactly delta / 2^k
 * and a TD error of even 1 LSB moves Q on average: no dead zone, at the price
 * of a +-1 LSB dither. Only the low alpha_shift bits of rand16 are used, which
 * needs alpha_shift <= 16 for the step to stay unbiased. */
static inline int16_t fix_q_update_stochastic(int16_t q, int16_t reward, int16_t max_next,
                                              uint16_t gamma16, uint8_t alpha_shift,
                                              uint16_t rand16)
{
  int32_t delta = (int32_t)reward + fix_mul_q16(max_next, gamma16) - q;
  uint16_t u = rand16;
  if (alpha_shift < 16)
    u = (uint16_t)(u & ((1u << alpha_shift) - 1u));
  return fix_sat16((int32_t)q + fix_rshift_floor(delta + u, alpha_shift));
}

/* Index of a maximum of v[0 .. n-1], n >= 1. Among tied maxima it returns the
 * first one met when scanning cyclically from tie_offset % n: a fixed scan from
 * 0 would make every mote prefer action 0 on ties, which looks like
 * coordination and hides miscoordination (algorithms.md 1.3). Give each mote
 * its own offset (its id, or a fresh random number per decision). */
static inline uint8_t fix_argmax(const int16_t *v, uint8_t n, uint8_t tie_offset)
{
  uint8_t i, best, j;
  if (n <= 1)
    return 0;
  best = (uint8_t)(tie_offset % n);
  j = best;
  for (i = 1; i < n; i++) {
    j = (uint8_t)(j + 1 == n ? 0 : j + 1);
    if (v[j] > v[best])
      best = j;
  }
  return best;
}

/* Largest of v[0 .. n-1]; FIX16_UNVISITED (below every stored value) if n == 0. */
static inline int16_t fix_max(const int16_t *v, uint8_t n)
{
  int16_t m = FIX16_UNVISITED;
  uint8_t i;
  for (i = 0; i < n; i++)
    if (v[i] > m)
      m = v[i];
  return m;
}

#endif
