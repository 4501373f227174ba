/* The environments: which action a mote actually performs. */

#include <string.h>

#include "lightgrid.h"

static const char *const kind_names[] = { "deterministic", "partial", "full" };

int lg_env_parse_kind(const char *name, lg_env_kind_t *kind)
{
  int k;
  for (k = 0; k < 3; k++) {
    if (name && strcmp(name, kind_names[k]) == 0) {
      *kind = (lg_env_kind_t)k;
      return 0;
    }
  }
  return -1;
}

const char *lg_env_kind_name(lg_env_kind_t kind)
{
  if ((int)kind < 0 || (int)kind > 2)
    return "unknown";
  return kind_names[kind];
}

/* splitmix64: a 64-bit counter stepped by an odd constant, then mixed. */
static uint64_t next_random(uint64_t *state)
{
  uint64_t z;
  *state += 0x9E3779B97F4A7C15ULL;
  z = *state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void lg_env_init(lg_env_t *e, const lg_setting_t *s, lg_env_kind_t kind, double rho, uint64_t seed)
{
  int i;
  if (!(rho > 0.0))           /* also NaN */
    rho = 0.0;
  if (rho > 1.0)
    rho = 1.0;
  e->kind = kind;
  e->rho16 = (uint32_t)(rho * 65536.0 + 0.5);
  e->rng = seed;
  for (i = 0; i < LG_MAX_MOTES; i++) {
    uint8_t on = 0;
    if (i < s->motes) {
      if (kind == LG_FULL)
        on = 1;
      else if (kind == LG_PARTIAL)
        on = s->stochastic[i] ? 1 : 0;
    }
    e->stochastic[i] = on;
  }
}

uint8_t lg_env_perform(lg_env_t *e, uint8_t mote, uint8_t chosen)
{
  uint64_t x;
  if (mote >= LG_MAX_MOTES || chosen >= LG_LEVELS || !e->stochastic[mote])
    return chosen;
  x = next_random(&e->rng);
  /* The top 16 bits decide whether the mote slips (probability rho16/65536);
   * the lowest bit, which of the two other levels it performs. */
  if ((uint32_t)(x >> 48) >= e->rho16)
    return chosen;
  return (uint8_t)((chosen + 1 + (unsigned)(x & 1)) % LG_LEVELS);
}
