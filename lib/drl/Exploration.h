/* Action selection: epsilon-greedy and Boltzmann (softmax) in fixed point
 * (algorithms.md 1.3, 1.4). Random numbers come in as arguments (uint16_t,
 * uniform over 0 .. 65535) so that the caller decides where they come from
 * (RandomC on the mote, a seeded stream in tests).
 */
#ifndef DRL_EXPLORATION_H
#define DRL_EXPLORATION_H

#include <stdint.h>
#include "FixedPoint.h"
#include "ExpTable.h"

/* Uniform index in [0, n) from a 16-bit random number: the top bits of r * n,
 * which is fair to within one part in 65536 without a division. */
static inline uint8_t drl_uniform_index(uint16_t r, uint8_t n)
{
  return (uint8_t)(((uint32_t)r * n) >> 16);
}

/* The same over up to 65,535 actions (a centralized learner's joint ones). */
static inline uint16_t drl_uniform_index16(uint16_t r, uint16_t n)
{
  return (uint16_t)(((uint32_t)r * n) >> 16);
}

/* With probability eps16 / 65536 a uniformly random action (r2), otherwise a
 * greedy one with ties rotated by tie_offset (see fix_argmax). r1 and r2 must
 * be independent draws. */
static inline uint8_t drl_epsilon_greedy(const int16_t *q, uint8_t n, uint16_t eps16,
                                         uint16_t r1, uint16_t r2, uint8_t tie_offset)
{
  if (r1 < eps16)
    return drl_uniform_index(r2, n);
  return fix_argmax(q, n, tie_offset);
}

/* Boltzmann weights w_a = 65535 exp(-(m - v_a) / T), m = max v, read from
 * DRL_EXP_NEG at index x_a = round(16 (m - v_a) / T).
 *
 * The division by T happens once, in drl_boltzmann_set_temperature:
 * inv = floor(2^28 / T), so that x_a = round(d_a inv / 2^24). Overflow is ruled
 * out by cutoff = 16 T: for d_a < cutoff, d_a inv < 16 T 2^28 / T = 2^32, and
 * d_a >= cutoff means d_a / T >= 16, past the table's end (weight 0, and so
 * small that it rounds to 0 anyway). Truncating inv moves x_a by less than
 * d_a / 2^24 < 0.004 steps; rounding x_a to the nearest 1/16 bounds each
 * weight's error by a factor e^(+-1/32) (3 %), against which the table's own
 * rounding (1/2 LSB in 65535) is negligible. Interpolating between entries
 * would cut that to ~0.05 % for one more table read and multiply; Boltzmann
 * exploration has no use for it.
 *
 * T is in the values' fixed-point units (T_real * 2^F), clamped to [1, 2^24]:
 * at 2^24 every difference an int16 can hold is already below 1/32 of T, so
 * all weights are 65535 and a larger T would change nothing. */
#ifndef DRL_BOLTZMANN_MAX_N
#define DRL_BOLTZMANN_MAX_N 8 /* actions per pick: the weights live on the stack */
#endif
#define DRL_BOLTZMANN_T_MAX ((uint32_t)1 << 24)

typedef struct {
  uint32_t temperature; /* T in value units, 1 .. DRL_BOLTZMANN_T_MAX */
  uint32_t inv;         /* floor(2^28 / T) */
  uint32_t cutoff;      /* 16 T: differences at or above this have weight 0 */
} drl_boltzmann_t;

/* The one 32-bit division (a few hundred cycles on the AVR), so call it when T
 * has changed enough to matter, e.g. every 16 plays (algorithms.md 1.5). */
static inline void drl_boltzmann_set_temperature(drl_boltzmann_t *b, uint32_t t_fix)
{
  if (t_fix < 1)
    t_fix = 1;
  if (t_fix > DRL_BOLTZMANN_T_MAX)
    t_fix = DRL_BOLTZMANN_T_MAX;
  b->temperature = t_fix;
  b->inv = ((uint32_t)1 << 28) / t_fix;
  b->cutoff = t_fix << DRL_EXP_NEG_STEP_SHIFT;
}

/* Weight for a difference d = m - v_a >= 0 (at most 65535, since the values are
 * int16_t). */
static inline uint16_t drl_boltzmann_weight(const drl_boltzmann_t *b, uint16_t d)
{
  uint16_t x;
  if (d >= b->cutoff)
    return 0;
  /* d * inv < 2^32 here (see above); ((p >> 23) + 1) >> 1 is p / 2^24
   * rounded without an addition that could carry out of 32 bits. */
  x = (uint16_t)(((((uint32_t)d * b->inv) >> 23) + 1) >> 1);
  /* x can still reach the table size (d / T in [15.97, 16)): weight 0. */
  if (x >= DRL_EXP_NEG_SIZE)
    return 0;
  return drl_exp_neg(x);
}

/* Fills w[0 .. n-1] and returns their sum W. A maximal value has weight 65535,
 * so W >= 65535 whenever n >= 1; W < 2^24 for any n <= 255. */
static inline uint32_t drl_boltzmann_weights(const drl_boltzmann_t *b, const int16_t *v,
                                             uint8_t n, uint16_t *w)
{
  int16_t m = fix_max(v, n);
  uint32_t sum = 0;
  uint8_t a;
  for (a = 0; a < n; a++) {
    /* m - v[a] is in [0, 65535]: int32_t arithmetic, then exact in uint16_t. */
    w[a] = drl_boltzmann_weight(b, (uint16_t)((int32_t)m - v[a]));
    sum += w[a];
  }
  return sum;
}

/* Samples an index with probability w[a] / total, total = sum(w) < 2^24.
 * u = rand16 * total / 2^16 is uniform over [0, total) up to the 16-bit
 * resolution of rand16; total can exceed 2^16, so the product is split into
 * 16 x 16 -> 32-bit halves. Returns n - 1 if all weights are 0. */
static inline uint8_t drl_sample_weighted_sum(const uint16_t *w, uint8_t n, uint32_t total,
                                              uint16_t rand16)
{
  uint32_t u = (uint32_t)rand16 * (uint16_t)(total >> 16)
               + (((uint32_t)rand16 * (uint16_t)total) >> 16);
  uint8_t a;
  if (n == 0)
    return 0;
  for (a = 0; a + 1 < n; a++) {
    if (u < w[a])
      return a;
    u -= w[a];
  }
  return (uint8_t)(n - 1);
}

/* The same, summing the weights itself; also serves a policy vector in Q0.16
 * (WoLF-PHC samples from pi directly). */
static inline uint8_t drl_sample_weighted(const uint16_t *w, uint8_t n, uint16_t rand16)
{
  uint32_t total = 0;
  uint8_t a;
  for (a = 0; a < n; a++)
    total += w[a];
  return drl_sample_weighted_sum(w, n, total, rand16);
}

/* Boltzmann choice among n <= DRL_BOLTZMANN_MAX_N actions (more are ignored:
 * their weights would not fit the buffer). */
static inline uint8_t drl_boltzmann_pick(const drl_boltzmann_t *b, const int16_t *v, uint8_t n,
                                         uint16_t rand16)
{
  uint16_t w[DRL_BOLTZMANN_MAX_N];
  if (n > DRL_BOLTZMANN_MAX_N)
    n = DRL_BOLTZMANN_MAX_N;
  if (n == 0)
    return 0;
  return drl_sample_weighted_sum(w, n, drl_boltzmann_weights(b, v, n, w), rand16);
}

#endif
