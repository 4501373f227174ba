#include <stdlib.h>
#include <string.h>

#include "sim_room.h"

#define MS_TICKS(ms) ((sim_time_t)(ms) * (SIM_TICKS_PER_SEC / 1000))

typedef struct {
  sim_event_t *observed;
  uint8_t acted;
  uint8_t chosen, greedy, performed;
  uint8_t state;
  int32_t reward;
  uint32_t observations;
  int64_t reward_sum;
} member_t;

typedef struct {
  uint32_t iteration;
  uint8_t chosen[LG_MAX_MOTES], performed[LG_MAX_MOTES], greedy[LG_MAX_MOTES];
  lg_outcome_t outcome;
} snapshot_t;

typedef struct {
  int64_t reward_sum;
  uint32_t greedy_optimal;
  uint32_t iterations;
} window_t;

static struct {
  int active;
  lg_setting_t setting;
  lg_env_t env;
  lg_env_kind_t kind;
  double rho;
  uint32_t limit;
  uint8_t *optimal;            /* per joint index */
  member_t member[LG_MAX_MOTES];
  uint8_t acted;               /* members that acted in the open iteration */
  int closed;                  /* the last iteration has been evaluated */
  sim_room_stats_t stats;
  int64_t last_not_optimal;
  sim_event_t deadline, stop;
  uint32_t window;
  window_t *windows;
  uint32_t *snapshot_at;
  snapshot_t *snapshots;
  uint32_t n_snapshot_at, n_snapshots;
} room;

static void evaluate(void);

static void deadline_passed(sim_event_t *e)
{
  (void)e;
  if (room.acted > 0)
    evaluate();
}

static void stop_run(sim_event_t *e)
{
  (void)e;
  sim_request_stop();
}

void sim_room_disable(void)
{
  free(room.optimal);
  free(room.windows);
  free(room.snapshot_at);
  free(room.snapshots);
  memset(&room, 0, sizeof room);
}

int sim_room_configure(const char *setting_path, const char *environment, double rho,
                       uint64_t seed, uint32_t iterations, uint32_t window)
{
  char err[512];
  lg_setting_t s;
  lg_env_kind_t kind;
  if (lg_setting_load(setting_path, &s, err, sizeof err)) {
    sim_set_error("%s", err);
    return -1;
  }
  if (lg_env_parse_kind(environment, &kind)) {
    sim_set_error("environment '%s' is not one of deterministic, partial, full", environment);
    return -1;
  }
  if (!(rho >= 0 && rho <= 1)) {
    sim_set_error("rho %g is not a probability in [0, 1]", rho);
    return -1;
  }
  if (iterations == 0) {
    sim_set_error("a run needs at least one iteration");
    return -1;
  }
  if (s.motes + 1 > sim_max_motes()) {
    sim_set_error("setting %s has %d motes: the simulation needs %d (node 0 is the room)",
                  setting_path, s.motes, s.motes + 1);
    return -1;
  }
  sim_room_disable();
  room.setting = s;
  room.kind = kind;
  room.rho = rho;
  room.limit = iterations;
  /* Its own stream: the environment's draws do not depend on the radio's. */
  lg_env_init(&room.env, &room.setting, kind, rho, seed ^ 0x6c69676874677269ULL);
  uint32_t joints = lg_joint_count(&s);
  room.optimal = sim_must_calloc(joints, "the optimal joint actions");
  uint32_t *best = sim_must_calloc(joints * sizeof *best, "the optimal joint actions");
  int32_t r;
  int n = lg_optimal_set(&s, best, (int)joints, &r);
  for (int i = 0; i < n; i++)
    room.optimal[best[i]] = 1;
  free(best);
  room.window = window;
  if (window)
    room.windows = sim_must_calloc((iterations + window - 1) / window * sizeof *room.windows,
                                   "the reward windows");
  room.last_not_optimal = -1;
  sim_event_init(&room.deadline, SIM_EV_ROOM, deadline_passed);
  room.deadline.force = 1;
  sim_event_init(&room.stop, SIM_EV_ROOM, stop_run);
  room.stop.force = 1;
  room.active = 1;
  return 0;
}

int sim_room_active(void) { return room.active; }
const lg_setting_t *sim_room_setting(void) { return &room.setting; }
lg_env_kind_t sim_room_environment(void) { return room.kind; }
double sim_room_rho(void) { return room.rho; }

static member_t *current_member(void)
{
  int k = sim_node();
  if (!room.active || k < 1 || k > room.setting.motes)
    return NULL;
  return &room.member[k - 1];
}

int sim_room_member(void) { return current_member() != NULL; }

void sim_room_register(sim_event_t *observed)
{
  member_t *m = current_member();
  if (m)
    m->observed = observed;
}

int sim_room_act(uint8_t level, uint8_t greedy)
{
  member_t *m = current_member();
  if (!m || room.closed || level >= LG_LEVELS || m->acted)
    return -1;
  m->acted = 1;
  m->chosen = level;
  m->greedy = greedy < LG_LEVELS ? greedy : 0;
  if (room.acted++ == 0)
    sim_queue_insert_for(&room.deadline, 0, sim_time() + MS_TICKS(SIM_ROOM_DEADLINE_MS));
  if (room.acted == room.setting.motes)
    evaluate();
  return 0;
}

void sim_room_observation(uint32_t *iteration, uint8_t *state, int32_t *reward, uint8_t *last)
{
  member_t *m = current_member();
  if (!m)
    return;
  *iteration = room.stats.iterations - 1;
  *state = m->state;
  *reward = m->reward;
  *last = (uint8_t)room.closed;
}

static void record(uint32_t t, const uint8_t *greedy, const lg_outcome_t *out, uint32_t performed)
{
  sim_room_stats_t *st = &room.stats;
  uint32_t g = lg_joint_index(&room.setting, greedy);
  int greedy_ok = room.optimal[g];
  st->global_reward_sum += out->global;
  st->dark_cells += out->dark;
  st->lit_once_cells += out->lit_once;
  st->overlit_cells += out->overlit;
  st->lamp_cost_sum += out->lamp_cost;
  st->greedy_optimal += (uint32_t)greedy_ok;
  st->performed_optimal += room.optimal[performed];
  st->final_greedy = g;
  if (!greedy_ok)
    room.last_not_optimal = t;
  if (room.window) {
    window_t *w = &room.windows[t / room.window];
    w->reward_sum += out->global;
    w->greedy_optimal += (uint32_t)greedy_ok;
    w->iterations++;
  }
}

static void snapshot(uint32_t t, const uint8_t *chosen, const uint8_t *performed,
                     const uint8_t *greedy, const lg_outcome_t *out)
{
  for (uint32_t i = 0; i < room.n_snapshot_at; i++) {
    if (room.snapshot_at[i] != t)
      continue;
    snapshot_t *s = &room.snapshots[room.n_snapshots++];
    s->iteration = t;
    memcpy(s->chosen, chosen, LG_MAX_MOTES);
    memcpy(s->performed, performed, LG_MAX_MOTES);
    memcpy(s->greedy, greedy, LG_MAX_MOTES);
    s->outcome = *out;
    return;
  }
}

static void evaluate(void)
{
  const lg_setting_t *s = &room.setting;
  uint8_t chosen[LG_MAX_MOTES] = { 0 }, performed[LG_MAX_MOTES] = { 0 }, greedy[LG_MAX_MOTES] = { 0 };
  lg_outcome_t out;
  sim_queue_cancel(&room.deadline);
  for (int i = 0; i < s->motes; i++) {
    member_t *m = &room.member[i];
    if (m->acted)
      m->performed = lg_env_perform(&room.env, (uint8_t)i, m->chosen);
    else
      room.stats.missing_acts++;
    chosen[i] = m->acted ? m->chosen : m->performed;
    performed[i] = m->performed;
    greedy[i] = m->greedy;
  }
  lg_room_eval(s, performed, &out);
  uint32_t t = room.stats.iterations++;
  record(t, greedy, &out, lg_joint_index(s, performed));
  snapshot(t, chosen, performed, greedy, &out);
  if (room.stats.iterations == room.limit) {
    room.closed = 1;
    sim_queue_insert_for(&room.stop, 0, sim_time() + MS_TICKS(SIM_ROOM_GRACE_MS));
  }
  sim_time_t when = sim_time() + MS_TICKS(SIM_ROOM_SENSE_MS);
  for (int i = 0; i < s->motes; i++) {
    member_t *m = &room.member[i];
    m->state = out.state[i];
    if (!m->acted)
      continue;
    m->acted = 0;
    m->reward = out.local[i];
    m->observations++;
    m->reward_sum += out.local[i];
    if (m->observed)
      sim_queue_insert_for(m->observed, (uint16_t)(i + 1), when);
  }
  room.acted = 0;
}

void sim_room_stats(sim_room_stats_t *out)
{
  *out = room.stats;
  uint32_t n = room.stats.iterations;
  if (n == 0 || room.last_not_optimal == (int64_t)n - 1)
    out->converged_at = -1;
  else
    out->converged_at = room.last_not_optimal + 1;
}

void sim_room_mote(int node, sim_room_mote_t *out)
{
  memset(out, 0, sizeof *out);
  if (!room.active || node < 1 || node > room.setting.motes)
    return;
  const member_t *m = &room.member[node - 1];
  out->observations = m->observations;
  out->reward_sum = m->reward_sum;
  out->level = m->performed;
  out->state = m->state;
}

uint32_t sim_room_window_size(void) { return room.window; }

int sim_room_window(uint32_t w, double *mean_reward, double *greedy_optimal_fraction)
{
  if (!room.window || (uint64_t)w * room.window >= room.stats.iterations)
    return 0;
  const window_t *x = &room.windows[w];
  *mean_reward = (double)x->reward_sum / x->iterations;
  *greedy_optimal_fraction = (double)x->greedy_optimal / x->iterations;
  return 1;
}

int sim_room_snapshot_at(uint32_t iteration)
{
  if (!room.active)
    return -1;
  uint32_t n = room.n_snapshot_at + 1;
  room.snapshot_at = sim_must_realloc(room.snapshot_at, n * sizeof *room.snapshot_at, "snapshots");
  room.snapshots = sim_must_realloc(room.snapshots, n * sizeof *room.snapshots, "snapshots");
  room.snapshot_at[room.n_snapshot_at++] = iteration;
  return 0;
}

uint32_t sim_room_snapshot_count(void) { return room.n_snapshots; }

int sim_room_snapshot(uint32_t i, uint32_t *iteration, uint8_t *chosen, uint8_t *performed,
                      uint8_t *greedy, lg_outcome_t *outcome)
{
  if (i >= room.n_snapshots)
    return 0;
  const snapshot_t *s = &room.snapshots[i];
  *iteration = s->iteration;
  memcpy(chosen, s->chosen, LG_MAX_MOTES);
  memcpy(performed, s->performed, LG_MAX_MOTES);
  memcpy(greedy, s->greedy, LG_MAX_MOTES);
  *outcome = s->outcome;
  return 1;
}
