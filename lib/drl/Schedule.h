/* Exponential decay schedules (algorithms.md 1.5): a factor e(t) = f^t, f < 1,
 * kept in Q0.24 and advanced by one multiply per step, from which temperatures,
 * epsilons or learning rates are read as floor_value + (start - floor_value) e.
 *
 * Why Q0.24 and not Q0.16: rounding e * f in Q0.16 stops changing e once
 * e * (1 - f) < 1/2 LSB. For f = e^-1e-4 that happens at e ~ 0.08; in Q0.24 it
 * happens 256 times lower (e ~ 3e-4), and the rounding error of each step is
 * 256 times smaller relative to e.
 *
 * Why the factor is kept in Q0.32 (drl_decay_init32): a Q0.16 factor d16 can be
 * off by 1/2 LSB = 7.6e-6 from e^-s, so the decay rate is off by up to
 * 7.6e-6 / s relative: 0.1 % for s = 0.006 (irrelevant: e is ~0 after 3000
 * steps) but 7 % for s = 1e-4, i.e. e(60000) would be e^-6.4 instead of e^-6.
 * d32 = round(2^32 e^-s) removes that; drl_decay_init(d16) still takes the
 * Q0.16 constant of the reference text and is exactly d32 = d16 * 2^16.
 *
 * The constants are computed off the mote, no float on the AVR:
 *     d16 = round(65536 * exp(-s)),  d32 = round(4294967296 * exp(-s))
 * (python3 lib/drl/gen_exp_table.py --decay S prints both). For example
 *     s = 0.006: d16 = 65144, d32 = 4269274647   (FMQ, algorithms.md 6.1)
 *     s = 1e-4:  d16 = 65529, d32 = 4294537821
 * A geometric schedule T <- T * beta uses d = round(2^N * beta) the same way.
 */
#ifndef DRL_SCHEDULE_H
#define DRL_SCHEDULE_H

#include <stdint.h>

#define DRL_DECAY_ONE ((uint32_t)1 << 24) /* e = 1.0 in Q0.24 */

typedef struct {
  uint32_t e;   /* current factor, Q0.24, 0 <= e <= DRL_DECAY_ONE */
  uint32_t d32; /* per-step factor f, Q0.32 */
} drl_decay_t;

static inline void drl_decay_init32(drl_decay_t *d, uint32_t d32)
{
  d->e = DRL_DECAY_ONE;
  d->d32 = d32;
}

static inline void drl_decay_init(drl_decay_t *d, uint16_t d16)
{
  drl_decay_init32(d, (uint32_t)d16 << 16);
}

/* e <- round(e * f), exactly, from four 16 x 16 -> 32-bit partial products
 * (no 64-bit arithmetic on the mote). Rounding rather than truncating matters:
 * truncation loses 1/2 LSB per step on average, which near the end of a slow
 * schedule is a sizeable part of the step itself (for s = 1e-4 it leaves
 * e(60000) 12 % low; rounding: under 1 %). e never increases; it stops
 * decreasing at about 2^-25 / s (5e-6 for s = 0.006), which drl_decay_value
 * turns into a value a hair above floor_value. */
static inline void drl_decay_step(drl_decay_t *d)
{
  uint16_t eh = (uint16_t)(d->e >> 16), el = (uint16_t)d->e;
  uint16_t fh = (uint16_t)(d->d32 >> 16), fl = (uint16_t)d->d32;
  /* e * f = eh fh 2^32 + (eh fl + el fh) 2^16 + el fl; the 2^31 added for
   * rounding is 2^15 in the middle column. el * fh can reach ~2^32, so its
   * low half is carried separately instead of summed with the rest. */
  uint32_t mid = (uint32_t)el * fh;
  uint32_t rest = (uint32_t)eh * fl + 0x8000u + (((uint32_t)el * fl) >> 16);
  d->e = (uint32_t)eh * fh + (mid >> 16) + (((mid & 0xFFFFu) + rest) >> 16);
}

/* round(a * e / 2^24) for a, e <= 2^24, split the same way as above. */
static inline uint32_t drl_mul_q24(uint32_t a, uint32_t e)
{
  uint16_t ah = (uint16_t)(a >> 16), al = (uint16_t)a;
  uint16_t eh = (uint16_t)(e >> 16), el = (uint16_t)e;
  /* ah, eh <= 256, so the middle column stays below 2^26. */
  uint32_t mid = (uint32_t)ah * el + (uint32_t)al * eh + 0x80u + (((uint32_t)al * el) >> 16);
  return (((uint32_t)ah * eh) << 8) + (mid >> 8);
}

/* floor_value + (start - floor_value) * e, rounded; start and floor_value up
 * to 2^24 each, in whatever units the caller uses (Q0.16 epsilon, temperature
 * in value units, ...). start < floor_value gives a rising schedule. */
static inline uint32_t drl_decay_value(const drl_decay_t *d, uint32_t start, uint32_t floor_value)
{
  uint8_t rising = start < floor_value;
  uint32_t p = drl_mul_q24(rising ? floor_value - start : start - floor_value, d->e);
  return rising ? floor_value - p : floor_value + p;
}

/* FMQ's temperature T(x) = e^(-s x) max_temp + 1 (algorithms.md 6.1) in the
 * values' fixed-point units (frac = F), with d initialised from e^-s and stepped
 * once per play; feed it to drl_boltzmann_set_temperature. Needs
 * (max_temp + 1) * 2^frac <= 2^24, e.g. max_temp = 499 with frac <= 15. */
static inline uint32_t drl_fmq_temperature(const drl_decay_t *d, uint16_t max_temp, uint8_t frac)
{
  return drl_decay_value(d, ((uint32_t)max_temp + 1) << frac, (uint32_t)1 << frac);
}

#endif
