/* libFuzzer harness for the variable-elimination planner (lib/drl/ve/ve_plan.c)
 * and the elimination steps it plans for (VariableElimination.h).
 *
 * Input: byte 0 gives n = 1 + (b0 & 7) agents; bit 7 set hands the next
 * eight adjacency masks to ve_plan as they are (so that malformed graphs are
 * tried), clear makes them a valid graph (symmetric, no self loop, nothing
 * at or above n). Then int8 payoffs: 3 unary entries per agent, 9 per edge
 * (missing bytes count as 0); what is left names the header's prefix.
 * Properties:
 *  - ve_plan returns -1, leaving the plan untouched, exactly for graphs the
 *    header calls bad, and 0 otherwise;
 *  - a plan is consistent: order is a permutation and position its inverse;
 *    eliminating in that order gives exactly the scopes; components are
 *    eliminated whole, in order of their lowest id, with their last agent as
 *    root; the recipient is the earliest-eliminated agent of the scope;
 *    senders, owned edges (each edge by exactly one endpoint, the first
 *    eliminated), width and max_table agree;
 *  - every step's inputs meet ve_inputs_ok, and running the protocol
 *    (ve_eliminate forward, ve_best_response backward) gives a joint action
 *    whose payoff is the brute-force maximum over all 3^n joint actions, and
 *    the roots' messages add up to that maximum;
 *  - ve_plan_write_header succeeds exactly for a C-identifier prefix and
 *    writes the plan's size into the text. */
#define _GNU_SOURCE
#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"

#define VE_MAX_TABLE 6561      /* 3^8: any plan of 8 agents fits */
#define VE_ASSERT(cond) FUZZ_CHECK(cond, "ve_eliminate called outside its preconditions")
#include "ve_plan.h"

#define A VE_ACTIONS

static int graph_ok(uint8_t n, const uint8_t *adj)
{
  for (int i = 0; i < n; i++) {
    if ((adj[i] >> i) & 1)
      return 0;
    if (n < 8 && (adj[i] >> n))
      return 0;
    for (int j = 0; j < n; j++)
      if (((adj[i] >> j) & 1) != ((adj[j] >> i) & 1))
        return 0;
  }
  return 1;
}

static uint8_t reach(uint8_t n, const uint8_t *adj, uint8_t start)
{
  uint8_t seen = (uint8_t)(1u << start), more = 1;
  while (more) {
    more = 0;
    for (int i = 0; i < n; i++)
      if (((seen >> i) & 1) && (adj[i] & ~seen)) {
        seen |= adj[i];
        more = 1;
      }
  }
  return seen;
}

static void check_plan(const ve_plan_t *p, uint8_t n, const uint8_t *adj)
{
  uint8_t g[8], seen = 0, done = 0;
  int width = 0;
  FUZZ_CHECK(p->n == n && p->actions == A && memcmp(p->adj, adj, n) == 0, "header fields");
  for (int k = 0; k < n; k++) {
    uint8_t v = p->order[k];
    FUZZ_CHECK(v < n && !((seen >> v) & 1), "order[%d] = %d is not a new agent", k, v);
    seen |= (uint8_t)(1u << v);
    FUZZ_CHECK(p->position[v] == k, "position[%d] = %d, order says %d", v, p->position[v], k);
  }
  /* eliminating in the plan's order gives the plan's scopes */
  memcpy(g, adj, n);
  for (int k = 0; k < n; k++) {
    uint8_t v = p->order[k];
    FUZZ_CHECK(p->scope[v] == g[v], "scope of %d is 0x%02x, elimination gives 0x%02x", v,
               p->scope[v], g[v]);
    for (int i = 0; i < n; i++)
      if ((g[v] >> i) & 1)
        g[i] = (uint8_t)((g[i] | g[v]) & ~(1u << i) & ~(1u << v));
    g[v] = 0;
  }
  /* components whole, in order of lowest id, last agent the root */
  for (int k = 0; k < n;) {
    uint8_t first = 0, comp;
    while ((done >> first) & 1)
      first++;
    comp = reach(n, adj, first);
    int size = __builtin_popcount(comp);
    for (int j = 0; j < size; j++, k++) {
      uint8_t v = p->order[k];
      FUZZ_CHECK((comp >> v) & 1, "agent %d eliminated inside another component", v);
      FUZZ_CHECK(p->component[v] == p->order[k + size - 1 - j], "component of %d", v);
      done |= (uint8_t)(1u << v);
    }
    uint8_t root = p->order[k - 1];
    FUZZ_CHECK(p->scope[root] == 0 && p->recipient[root] == VE_NO_AGENT, "root %d has a scope", root);
  }
  uint8_t roots = 0;
  for (int i = 0; i < n; i++) {
    uint8_t later = 0, senders = 0, r = VE_NO_AGENT;
    for (int j = 0; j < n; j++) {
      if (p->position[j] > p->position[i])
        later |= (uint8_t)(1u << j);
      if (((p->scope[i] >> j) & 1) && (r == VE_NO_AGENT || p->position[j] < p->position[r]))
        r = (uint8_t)j;
      if (p->recipient[j] == i)
        senders |= (uint8_t)(1u << j);
    }
    FUZZ_CHECK((p->scope[i] & ~later) == 0, "scope of %d holds an earlier agent", i);
    FUZZ_CHECK(p->recipient[i] == r, "recipient of %d is %d, not %d", i, p->recipient[i], r);
    FUZZ_CHECK(p->senders[i] == senders, "senders of %d", i);
    FUZZ_CHECK(p->owned_edges[i] == (adj[i] & later), "owned edges of %d", i);
    if (r == VE_NO_AGENT)
      roots |= (uint8_t)(1u << i);
    else /* what agent i sends fits its recipient's bucket */
      FUZZ_CHECK((p->scope[i] & ~(p->scope[r] | (1u << r))) == 0, "message of %d does not fit %d", i, r);
    if (__builtin_popcount(p->scope[i]) > width)
      width = __builtin_popcount(p->scope[i]);
  }
  FUZZ_CHECK(p->roots == roots, "roots 0x%02x, recipients say 0x%02x", p->roots, roots);
  FUZZ_CHECK(p->width == width, "width %d, scopes say %d", p->width, width);
  uint32_t t = 1;
  for (int i = 0; i < width; i++)
    t *= A;
  FUZZ_CHECK(p->max_table == t, "max_table %u, not %u", p->max_table, t);
}

typedef struct {
  int16_t unary[8][A];
  int16_t edge[8][8][A][A];   /* edge[i][j][a_i][a_j], both orientations filled */
} payoff_t;

/* The checks' own arithmetic needs no sanitizer and is most of the time spent. */
#define UNCHECKED __attribute__((no_sanitize("address", "undefined")))

UNCHECKED static int32_t value(uint8_t n, const uint8_t *adj, const payoff_t *q, const uint8_t *joint)
{
  int32_t v = 0;
  for (int i = 0; i < n; i++) {
    v += q->unary[i][joint[i]];
    for (int j = i + 1; j < n; j++)
      if ((adj[i] >> j) & 1)
        v += q->edge[i][j][joint[i]][joint[j]];
  }
  return v;
}

UNCHECKED static int32_t brute_force(uint8_t n, const uint8_t *adj, const payoff_t *q)
{
  uint8_t j[8] = { 0 };
  int32_t best = INT32_MIN;
  for (;;) {
    int32_t v = value(n, adj, q, j);
    int i;
    if (v > best)
      best = v;
    for (i = 0; i < n && ++j[i] == A; i++)   /* odometer over all 3^n */
      j[i] = 0;
    if (i == n)
      return best;
  }
}

static void run_protocol(const ve_plan_t *p, uint8_t n, const uint8_t *adj, const payoff_t *q)
{
  static ve_msg_t msg[8];
  static uint8_t br[8][VE_MAX_TABLE];
  uint8_t joint[8] = { 0 };
  int32_t best = INT32_MIN, roots_sum = 0;

  for (int k = 0; k < n; k++) {
    uint8_t v = p->order[k], other[8], n_pairs = 0, n_in = 0;
    int16_t pair[8][A][A];
    ve_msg_t in[8];
    for (int j = 0; j < n; j++) {
      if ((p->owned_edges[v] >> j) & 1) {
        other[n_pairs] = (uint8_t)j;
        memcpy(pair[n_pairs++], q->edge[v][j], sizeof pair[0]);
      }
      if ((p->senders[v] >> j) & 1)
        in[n_in++] = msg[j];
    }
    FUZZ_CHECK(ve_inputs_ok(v, p->scope[v], other, n_pairs, in, n_in), "inputs of agent %d", v);
    ve_eliminate(v, p->scope[v], q->unary[v], (const int16_t(*)[A][A])pair, other, n_pairs, in, n_in,
                 &msg[v], br[v]);
    FUZZ_CHECK(msg[v].scope == p->scope[v], "message scope of %d", v);
    if (p->recipient[v] == VE_NO_AGENT)
      roots_sum += msg[v].table[0];
  }
  for (int k = n - 1; k >= 0; k--) {
    uint8_t v = p->order[k];
    joint[v] = ve_best_response(p->scope[v], br[v], joint);
    FUZZ_CHECK(joint[v] < A, "action %d of agent %d", joint[v], v);
  }
  best = brute_force(n, adj, q);
  FUZZ_CHECK(value(n, adj, q, joint) == best, "VE's joint action is worth %d, the best is %d",
             value(n, adj, q, joint), best);
  FUZZ_CHECK(roots_sum == best, "roots' messages add up to %d, the best is %d", roots_sum, best);
}

static void check_header(const ve_plan_t *p, const char *prefix)
{
  char *buf = NULL, want[64];
  size_t len = 0;
  int ident = prefix[0] && (isalpha((unsigned char)prefix[0]) || prefix[0] == '_');
  for (const char *c = prefix; *c; c++)
    ident = ident && (isalnum((unsigned char)*c) || *c == '_');
  FILE *f = open_memstream(&buf, &len);
  FUZZ_CHECK(f != NULL, "open_memstream");
  int rc = ve_plan_write_header(f, p, prefix);
  fclose(f);
  FUZZ_CHECK(rc == (ident ? 0 : -1), "prefix '%s': returned %d", prefix, rc);
  if (rc == 0) {
    snprintf(want, sizeof want, "\n#define %s_N %u\n", prefix, (unsigned)p->n);
    FUZZ_CHECK(strstr(buf, want) != NULL, "header lacks '%s'", want + 1);
    snprintf(want, sizeof want, "\n#define %s_WIDTH %u\n", prefix, (unsigned)p->width);
    FUZZ_CHECK(strstr(buf, want) != NULL, "header lacks '%s'", want + 1);
    FUZZ_CHECK(len > 0 && buf[len - 1] == '\n' && strlen(buf) == len, "header text");
  }
  free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  uint8_t n, adj[8] = { 0 };
  size_t at = 9;
  ve_plan_t plan, poison;
  payoff_t q;
  char prefix[17];

  if (size < 1)
    return 0;
  n = (uint8_t)(1 + (data[0] & 7));
  for (int i = 0; i < 8; i++)
    adj[i] = (size_t)(1 + i) < size ? data[1 + i] : 0;
  if (!(data[0] & 0x80)) {
    uint8_t mask = (uint8_t)((1u << n) - 1u);
    for (int i = 0; i < 8; i++)
      adj[i] &= (uint8_t)(mask & ~(1u << i));
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++)
        if ((adj[i] >> j) & 1)
          adj[j] |= (uint8_t)(1u << i);
  }

  memset(&poison, 0x5A, sizeof poison);
  plan = poison;
  int rc = ve_plan(n, adj, &plan);
  int ok = graph_ok(n, adj);
  FUZZ_CHECK(rc == (ok ? 0 : -1), "ve_plan returned %d for a %s graph", rc, ok ? "good" : "bad");
  FUZZ_CHECK(ve_plan(n, NULL, &plan) == -1 && ve_plan(n, adj, NULL) == -1 && ve_plan(0, adj, &plan) == -1 &&
             ve_plan(9, adj, &plan) == -1, "bad arguments accepted");
  if (rc) {
    FUZZ_CHECK(memcmp(&plan, &poison, sizeof plan) == 0, "plan changed on failure");
    return 0;
  }
  check_plan(&plan, n, adj);

  memset(&q, 0, sizeof q);
  for (int i = 0; i < n; i++)
    for (int a = 0; a < A; a++, at++)
      q.unary[i][a] = at < size ? (int8_t)data[at] : 0;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++)
      if ((adj[i] >> j) & 1)
        for (int a = 0; a < A; a++)
          for (int b = 0; b < A; b++, at++) {
            q.edge[i][j][a][b] = q.edge[j][i][b][a] = at < size ? (int8_t)data[at] : 0;
          }
  run_protocol(&plan, n, adj, &q);

  size_t plen = 0;
  while (at < size && plen < sizeof prefix - 1 && data[at])
    prefix[plen++] = (char)data[at++];
  prefix[plen] = '\0';
  check_header(&plan, plen ? prefix : "VE");
  return 0;
}
