/* The room: which cells each lamp lights, the rewards of a joint action, the
 * joint-action numbering, the optimal set and the coordination graph. The
 * count of a cell is found by asking every mote, so no array of the room is
 * needed (a few hundred operations per cell set, cheap even on a mote). */

#include "lightgrid.h"

static uint8_t level_of(const uint8_t *levels, int i)
{
  return levels[i] < LG_LEVELS ? levels[i] : 0;
}

static int absdiff(int a, int b)
{
  return a > b ? a - b : b - a;
}

/* Does mote i, at its level, light cell (r, c)? */
static int lights(const lg_setting_t *s, const uint8_t *levels, int i, int r, int c)
{
  uint8_t lv = level_of(levels, i);
  int rad;
  if (lv == 0)
    return 0;
  rad = s->radius[lv];
  return absdiff(r, s->row[i]) <= rad && absdiff(c, s->col[i]) <= rad;
}

static int count_at(const lg_setting_t *s, const uint8_t *levels, int r, int c)
{
  int i, n = 0;
  for (i = 0; i < s->motes; i++)
    n += lights(s, levels, i, r, c);
  return n;
}

/* The mote that owns cell (r, c) when it is dark. */
static int owner_of(const lg_setting_t *s, int r, int c)
{
  int i, best = 0;
  long bestd = -1;
  for (i = 0; i < s->motes; i++) {
    long dr = r - s->row[i], dc = c - s->col[i];
    long dist = dr * dr + dc * dc;
    if (bestd < 0 || dist < bestd) {
      bestd = dist;
      best = i;
    }
  }
  return best;
}

void lg_room_eval(const lg_setting_t *s, const uint8_t *levels, lg_outcome_t *out)
{
  int i, r, c;

  out->global = 0;
  out->dark = out->lit_once = out->overlit = 0;
  out->lamp_cost = 0;
  for (i = 0; i < LG_MAX_MOTES; i++) {
    out->local[i] = 0;
    out->state[i] = 0;
  }

  for (r = 0; r < s->rows; r++) {
    for (c = 0; c < s->cols; c++) {
      int n = count_at(s, levels, r, c);
      int32_t g, share, rest;
      if (n == 0) {
        out->dark++;
        out->global -= s->dark;
        out->local[owner_of(s, r, c)] -= s->dark;
        continue;
      }
      if (n == 1) {
        out->lit_once++;
        g = s->lit_once;
      } else {
        out->overlit++;
        g = -s->overlit;
      }
      out->global += g;
      /* Exact for a loaded setting; otherwise the remainder goes to the
       * first lamp, so the local rewards still add up to R. */
      share = g / n;
      rest = g - share * n;
      for (i = 0; i < s->motes; i++) {
        if (lights(s, levels, i, r, c)) {
          out->local[i] += share + rest;
          rest = 0;
        }
      }
    }
  }

  for (i = 0; i < s->motes; i++) {
    int32_t e = s->cost[level_of(levels, i)];
    int n = count_at(s, levels, s->row[i], s->col[i]);
    out->local[i] -= e;
    out->lamp_cost += e;
    out->state[i] = (uint8_t)(n >= 2 ? 2 : n);
  }
  out->global -= out->lamp_cost;
}

void lg_room_cells(const lg_setting_t *s, const uint8_t *levels, uint8_t *counts)
{
  int r, c;
  for (r = 0; r < s->rows; r++)
    for (c = 0; c < s->cols; c++)
      counts[r * s->cols + c] = (uint8_t)count_at(s, levels, r, c);
}

uint32_t lg_joint_count(const lg_setting_t *s)
{
  uint32_t n = 1;
  int i;
  for (i = 0; i < s->motes; i++)
    n *= LG_LEVELS;
  return n;
}

uint32_t lg_joint_index(const lg_setting_t *s, const uint8_t *levels)
{
  uint32_t index = 0;
  int i;
  for (i = 0; i < s->motes; i++)
    index = index * LG_LEVELS + level_of(levels, i);
  return index;
}

void lg_joint_levels(const lg_setting_t *s, uint32_t index, uint8_t *levels)
{
  int i;
  for (i = s->motes - 1; i >= 0; i--) {
    levels[i] = (uint8_t)(index % LG_LEVELS);
    index /= LG_LEVELS;
  }
}

void lg_joint_string(const lg_setting_t *s, const uint8_t *levels, char *buf)
{
  int i;
  for (i = 0; i < s->motes; i++)
    buf[i] = (char)('0' + level_of(levels, i));
  buf[s->motes] = '\0';
}

int lg_optimal_set(const lg_setting_t *s, uint32_t *indices, int max, int32_t *best)
{
  uint32_t j, total = lg_joint_count(s);
  uint8_t levels[LG_MAX_MOTES];
  lg_outcome_t o;
  int found = 0;
  int32_t top = 0;

  for (j = 0; j < total; j++) {
    lg_joint_levels(s, j, levels);
    lg_room_eval(s, levels, &o);
    if (found == 0 || o.global > top) {
      top = o.global;
      found = 0;
    }
    if (o.global == top) {
      if (found < max)
        indices[found] = j;
      found++;
    }
  }
  if (best)
    *best = top;
  return found;
}

uint8_t lg_neighbours(const lg_setting_t *s, uint8_t mote)
{
  uint8_t mask = 0;
  int i, reach = 2 * s->radius[2];
  if (mote >= s->motes)
    return 0;
  for (i = 0; i < s->motes; i++) {
    if (i == mote)
      continue;
    if (absdiff(s->row[i], s->row[mote]) <= reach && absdiff(s->col[i], s->col[mote]) <= reach)
      mask |= (uint8_t)(1u << i);
  }
  return mask;
}

void lg_reward_bounds(const lg_setting_t *s, int32_t *local_min, int32_t *local_max,
                      int32_t *global_min, int32_t *global_max)
{
  uint32_t j, total = lg_joint_count(s);
  uint8_t levels[LG_MAX_MOTES];
  lg_outcome_t o;
  int32_t lmin = 0, lmax = 0, gmin = 0, gmax = 0;
  int i;

  for (j = 0; j < total; j++) {
    lg_joint_levels(s, j, levels);
    lg_room_eval(s, levels, &o);
    if (j == 0) {
      gmin = gmax = o.global;
      lmin = lmax = o.local[0];
    }
    if (o.global < gmin) gmin = o.global;
    if (o.global > gmax) gmax = o.global;
    for (i = 0; i < s->motes; i++) {
      if (o.local[i] < lmin) lmin = o.local[i];
      if (o.local[i] > lmax) lmax = o.local[i];
    }
  }
  if (local_min) *local_min = lmin;
  if (local_max) *local_max = lmax;
  if (global_min) *global_min = gmin;
  if (global_max) *global_max = gmax;
}
