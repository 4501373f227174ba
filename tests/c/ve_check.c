/* Host driver for tests/test_variable_elimination.py: runs the VE planner
 * (lib/drl/ve/ve_plan.c) and the per-agent runtime (VariableElimination.h)
 * the way the motes would, and brute force for comparison.
 * Build: gcc -std=c99 -I lib/drl/ve tests/c/ve_check.c lib/drl/ve/ve_plan.c
 *        [-DVE_ACTIONS=2] [-DVE_MAX_TABLE=...]
 *
 * Input is whitespace-separated integers on stdin (strtol base 0, so 0x..
 * works). A graph is "n adj[0] .. adj[n-1]". A problem is a graph followed by
 * the unary tables (n rows of VE_ACTIONS values) and then, for every edge
 * i < j in ascending (i, j) order, its table [a_i][a_j] row-major.
 *
 * Subcommands:
 *   plan            graphs until EOF; per graph the plan (or "rc -1").
 *   header PREFIX   one graph; the ve_plan_write_header text.
 *   solve           problems until EOF; one result line each.
 *   random SEED COUNT LO HI
 *                   one graph; COUNT problems with table values uniform in
 *                   [LO, HI]; one result line each.
 *   elim            direct ve_eliminate calls, see do_elim.
 * A result line is
 *   ve_joint ve_value ve_joint_value bf_joint bf_value bf_argmax_count
 * with joint actions as indices in mixed radix over all agents (agent 0 least
 * significant); ve_value is the sum of the roots' messages, ve_joint_value the
 * payoff of the VE joint action recomputed from the tables; bf_joint is the
 * lowest-index maximizer and bf_argmax_count the number of maximizers.
 */
#include <assert.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define VE_ASSERT(cond) assert(cond)
#include "VariableElimination.h"
#include "ve_plan.h"

#define A VE_ACTIONS

static uint32_t rng_state;

static uint32_t rng32(void)
{
  uint32_t x = rng_state;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  rng_state = x;
  return x;
}

static int read_num(long *v)
{
  return scanf("%li", v) == 1;
}

static long need_num(void)
{
  long v;
  if (!read_num(&v)) {
    fprintf(stderr, "truncated input\n");
    exit(2);
  }
  return v;
}

static void die(const char *msg)
{
  fprintf(stderr, "%s\n", msg);
  exit(2);
}

/* ---- problem ---- */

typedef struct {
  uint8_t n;
  uint8_t adj[VE_MAX_AGENTS];
  int16_t unary[VE_MAX_AGENTS][A];
  /* pair[i][j][a_i][a_j], stored for both orientations of each edge. */
  int16_t pair[VE_MAX_AGENTS][VE_MAX_AGENTS][A][A];
} problem_t;

/* Reads "n adj..." into g; returns 0 at EOF, 1 on success, -1 if n is not
 * even plausible (the masks are still consumed when n <= 255). */
static int read_graph(uint8_t *n, uint8_t *adj, uint8_t cap)
{
  long v, i;
  if (!read_num(&v))
    return 0;
  if (v < 0 || v > 255)
    die("n out of range for the driver");
  *n = (uint8_t)v;
  for (i = 0; i < v; i++) {
    long m = need_num();
    if (i < cap)
      adj[i] = (uint8_t)m;
  }
  return v <= cap ? 1 : -1;
}

static int16_t clamp_in(long v)
{
  if (v < -32768 || v > 32767)
    die("table value out of int16 range");
  return (int16_t)v;
}

static void set_pair(problem_t *p, uint8_t i, uint8_t j, uint8_t ai, uint8_t aj, int16_t v)
{
  p->pair[i][j][ai][aj] = v;
  p->pair[j][i][aj][ai] = v;
}

static int read_problem(problem_t *p)
{
  uint8_t i, j, a, b;
  int r;
  memset(p, 0, sizeof *p);
  r = read_graph(&p->n, p->adj, VE_MAX_AGENTS);
  if (r == 0)
    return 0;
  if (r < 0)
    die("too many agents");
  for (i = 0; i < p->n; i++)
    for (a = 0; a < A; a++)
      p->unary[i][a] = clamp_in(need_num());
  for (i = 0; i < p->n; i++)
    for (j = (uint8_t)(i + 1); j < p->n; j++)
      if (p->adj[i] & (1u << j))
        for (a = 0; a < A; a++)
          for (b = 0; b < A; b++)
            set_pair(p, i, j, a, b, clamp_in(need_num()));
  return 1;
}

static void random_tables(problem_t *p, long lo, long hi)
{
  uint32_t span = (uint32_t)(hi - lo + 1);
  uint8_t i, j, a, b;
  for (i = 0; i < p->n; i++)
    for (a = 0; a < A; a++)
      p->unary[i][a] = (int16_t)(lo + (long)(rng32() % span));
  for (i = 0; i < p->n; i++)
    for (j = (uint8_t)(i + 1); j < p->n; j++)
      if (p->adj[i] & (1u << j))
        for (a = 0; a < A; a++)
          for (b = 0; b < A; b++)
            set_pair(p, i, j, a, b, (int16_t)(lo + (long)(rng32() % span)));
}

/* Exact payoff of a joint action (int32, no saturation). */
static int32_t payoff(const problem_t *p, const uint8_t *joint)
{
  int32_t v = 0;
  uint8_t i, j;
  for (i = 0; i < p->n; i++) {
    v += p->unary[i][joint[i]];
    for (j = (uint8_t)(i + 1); j < p->n; j++)
      if (p->adj[i] & (1u << j))
        v += p->pair[i][j][joint[i]][joint[j]];
  }
  return v;
}

static uint32_t joint_index(uint8_t n, const uint8_t *joint)
{
  uint32_t idx = 0;
  uint8_t i = n;
  while (i--)
    idx = idx * A + joint[i];
  return idx;
}

/* ---- brute force: every joint action, lowest index kept on ties ---- */

static void brute_force(const problem_t *p, uint32_t *best_idx, int32_t *best_val,
                        uint32_t *count)
{
  uint8_t joint[VE_MAX_AGENTS] = {0};
  uint32_t total = 1, idx;
  uint8_t i;
  for (i = 0; i < p->n; i++)
    total *= A;
  *count = 0;
  for (idx = 0; idx < total; idx++) {
    int32_t v = payoff(p, joint);
    if (idx == 0 || v > *best_val) {
      *best_val = v;
      *best_idx = idx;
      *count = 1;
    } else if (v == *best_val) {
      (*count)++;
    }
    for (i = 0; i < p->n; i++) { /* agent 0 turns fastest, as in joint_index */
      if (++joint[i] < A)
        break;
      joint[i] = 0;
    }
  }
}

/* ---- the distributed protocol, one struct per mote ----
 * Each mote holds only what it would hold on the hardware: its unary table,
 * the edge tables it owns, the messages it received, its best-response table
 * and the actions it was told. Messages are copied between motes, as the
 * radio would. */

typedef struct {
  int16_t unary[A];
  int16_t pair[VE_MAX_AGENTS][A][A];
  uint8_t pair_other[VE_MAX_AGENTS];
  uint8_t n_pairs;
  ve_msg_t inbox[VE_MAX_AGENTS];
  uint8_t n_in;
  uint8_t heard;         /* senders whose message arrived */
  uint8_t br[VE_MAX_TABLE];
  uint8_t known[VE_MAX_AGENTS];
  uint8_t known_mask;    /* agents whose action arrived */
  uint8_t action;
} mote_t;

static mote_t motes[VE_MAX_AGENTS];

static void run_ve(const problem_t *p, const ve_plan_t *plan, uint8_t *joint, int32_t *value)
{
  uint8_t k, i, j;
  ve_msg_t out;

  memset(motes, 0, sizeof motes);
  for (i = 0; i < p->n; i++) {
    mote_t *m = &motes[i];
    memcpy(m->unary, p->unary[i], sizeof m->unary);
    for (j = 0; j < p->n; j++) /* ascending, as ve_eliminate wants */
      if (plan->owned_edges[i] & (1u << j)) {
        memcpy(m->pair[m->n_pairs], p->pair[i][j], sizeof m->pair[0]);
        m->pair_other[m->n_pairs++] = j;
      }
  }

  /* Forward pass in elimination order. */
  *value = 0;
  for (k = 0; k < p->n; k++) {
    uint8_t l = plan->order[k];
    mote_t *m = &motes[l];
    if (m->heard != plan->senders[l])
      die("an agent's turn came before all its senders' messages");
    ve_eliminate(l, plan->scope[l], m->unary, (const int16_t(*)[A][A])m->pair, m->pair_other,
                 m->n_pairs, m->inbox, m->n_in, &out, m->br);
    if (plan->recipient[l] == VE_NO_AGENT) {
      *value += out.table[0];
    } else {
      mote_t *r = &motes[plan->recipient[l]];
      r->inbox[r->n_in++] = out;
      r->heard |= (uint8_t)(1u << l);
    }
  }

  /* Backward pass: reverse order; each decision goes to every agent that has
   * the decider in its scope. */
  k = p->n;
  while (k--) {
    uint8_t l = plan->order[k];
    mote_t *m = &motes[l];
    if ((m->known_mask & plan->scope[l]) != plan->scope[l])
      die("an agent had to decide before its scope was fixed");
    m->action = ve_best_response(plan->scope[l], m->br, m->known);
    joint[l] = m->action;
    for (j = 0; j < p->n; j++)
      if (plan->scope[j] & (1u << l)) {
        motes[j].known[l] = m->action;
        motes[j].known_mask |= (uint8_t)(1u << l);
      }
  }
}

static void solve_and_print(const problem_t *p)
{
  ve_plan_t plan;
  uint8_t joint[VE_MAX_AGENTS] = {0};
  int32_t ve_val, bf_val = 0;
  uint32_t bf_idx = 0, count = 0;

  if (ve_plan(p->n, p->adj, &plan) != 0)
    die("bad graph");
  if (plan.max_table > VE_MAX_TABLE) {
    fprintf(stderr, "plan needs %lu table entries, VE_MAX_TABLE is %u\n",
            (unsigned long)plan.max_table, (unsigned)VE_MAX_TABLE);
    exit(3);
  }
  run_ve(p, &plan, joint, &ve_val);
  brute_force(p, &bf_idx, &bf_val, &count);
  printf("%lu %ld %ld %lu %ld %lu\n", (unsigned long)joint_index(p->n, joint), (long)ve_val,
         (long)payoff(p, joint), (unsigned long)bf_idx, (long)bf_val, (unsigned long)count);
}

/* ---- subcommands ---- */

static void print_row(const char *name, const uint8_t *v, uint8_t n)
{
  uint8_t i;
  printf("%s", name);
  for (i = 0; i < n; i++)
    printf(" %u", (unsigned)v[i]);
  printf("\n");
}

static int do_plan(void)
{
  uint8_t n, adj[VE_MAX_AGENTS + 8];
  int r;
  while ((r = read_graph(&n, adj, sizeof adj)) != 0) {
    ve_plan_t plan;
    memset(&plan, 0xA5, sizeof plan); /* "untouched" is then visible */
    if (r < 0 || ve_plan(n, adj, &plan) != 0) {
      printf("rc -1\n");
      if (plan.n != 0xA5)
        die("ve_plan wrote a plan and then failed");
      continue;
    }
    printf("rc 0\n");
    print_row("order", plan.order, n);
    print_row("position", plan.position, n);
    print_row("scope", plan.scope, n);
    print_row("recipient", plan.recipient, n);
    print_row("senders", plan.senders, n);
    print_row("owned", plan.owned_edges, n);
    print_row("component", plan.component, n);
    printf("roots %u\nwidth %u\nmax_table %lu\nactions %u\n", (unsigned)plan.roots,
           (unsigned)plan.width, (unsigned long)plan.max_table, (unsigned)plan.actions);
  }
  /* NULL pointers are refused too. */
  {
    ve_plan_t plan;
    uint8_t one = 0;
    if (ve_plan(1, NULL, &plan) != -1 || ve_plan(1, &one, NULL) != -1)
      die("NULL accepted");
  }
  return 0;
}

static int do_header(const char *prefix)
{
  uint8_t n, adj[VE_MAX_AGENTS];
  ve_plan_t plan;
  if (read_graph(&n, adj, VE_MAX_AGENTS) != 1 || ve_plan(n, adj, &plan) != 0)
    die("bad graph");
  return ve_plan_write_header(stdout, &plan, prefix) == 0 ? 0 : 1;
}

static int do_solve(void)
{
  static problem_t p;
  while (read_problem(&p))
    solve_and_print(&p);
  return 0;
}

static int do_random(long seed, long count, long lo, long hi)
{
  static problem_t p;
  long c;
  if (lo > hi || lo < -32768 || hi > 32767)
    die("bad range");
  memset(&p, 0, sizeof p);
  if (read_graph(&p.n, p.adj, VE_MAX_AGENTS) != 1)
    die("bad graph");
  rng_state = seed ? (uint32_t)seed : 0x9E3779B9u;
  for (c = 0; c < count; c++) {
    random_tables(&p, lo, hi);
    solve_and_print(&p);
  }
  return 0;
}

/* Direct calls of ve_eliminate, until EOF:
 *   self scope has_unary [A values] n_pairs {other A*A values}* n_in
 *   {scope A^|scope| values}*
 * prints "scope", then the message table, then the br table. */
static int do_elim(void)
{
  static ve_msg_t in[VE_MAX_AGENTS], out;
  static int16_t pair[VE_MAX_AGENTS][A][A];
  static uint8_t other[VE_MAX_AGENTS], br[VE_MAX_TABLE];
  int16_t unary[A];
  long v;
  while (read_num(&v)) {
    uint8_t self = (uint8_t)v, scope = (uint8_t)need_num(), np, ni, k, a, b;
    int has_unary = (int)need_num();
    uint16_t x, size;
    for (a = 0; a < A; a++)
      unary[a] = has_unary ? clamp_in(need_num()) : 0;
    np = (uint8_t)need_num();
    for (k = 0; k < np; k++) {
      other[k] = (uint8_t)need_num();
      for (a = 0; a < A; a++)
        for (b = 0; b < A; b++)
          pair[k][a][b] = clamp_in(need_num());
    }
    ni = (uint8_t)need_num();
    for (k = 0; k < ni; k++) {
      in[k].scope = (uint8_t)need_num();
      size = ve_table_size(in[k].scope);
      for (x = 0; x < size; x++)
        in[k].table[x] = clamp_in(need_num());
    }
    if (!ve_inputs_ok(self, scope, other, np, in, ni)) {
      printf("bad\n");
      continue;
    }
    ve_eliminate(self, scope, has_unary ? unary : NULL, (const int16_t(*)[A][A])pair, other,
                 np, in, ni, &out, br);
    size = ve_table_size(scope);
    printf("%u\n", (unsigned)out.scope);
    for (x = 0; x < size; x++)
      printf("%s%d", x ? " " : "", out.table[x]);
    printf("\n");
    for (x = 0; x < size; x++)
      printf("%s%u", x ? " " : "", (unsigned)br[x]);
    printf("\n");
  }
  return 0;
}

int main(int argc, char **argv)
{
  if (argc >= 2 && !strcmp(argv[1], "plan"))
    return do_plan();
  if (argc == 3 && !strcmp(argv[1], "header"))
    return do_header(argv[2]);
  if (argc >= 2 && !strcmp(argv[1], "solve"))
    return do_solve();
  if (argc == 6 && !strcmp(argv[1], "random"))
    return do_random(strtol(argv[2], NULL, 0), strtol(argv[3], NULL, 0),
                     strtol(argv[4], NULL, 0), strtol(argv[5], NULL, 0));
  if (argc >= 2 && !strcmp(argv[1], "elim"))
    return do_elim();
  fprintf(stderr, "usage: ve_check plan|header PREFIX|solve|random SEED COUNT LO HI|elim\n");
  return 2;
}
