/* Variable elimination (VE) for Coordinated Q-learning: the steps one agent
 * runs when VE is executed as radio messages between agents
 * (algorithms.md 7.3).
 *
 * Model. n <= VE_MAX_AGENTS agents, each with VE_ACTIONS actions. The team
 * payoff is a sum of a unary table u_i[a_i] per agent and a pairwise table
 * p_e[a_i][a_j] per edge of the coordination graph. A plan (ve_plan.c, built
 * on the host) fixes the elimination order; each edge table is OWNED by the
 * endpoint eliminated first, and each agent knows its scope (the agents its
 * outgoing message ranges over), its recipient and its senders.
 *
 * Protocol, per decision:
 *   forward: in elimination order, each agent waits for the messages of its
 *     senders, calls ve_eliminate and sends the resulting message to its
 *     recipient. A root (scope 0) computes a one-entry message that it keeps:
 *     the best payoff of its component; br[0] is its action.
 *   backward: in reverse order, each agent, once the actions of all agents in
 *     its scope are known, calls ve_best_response and makes its own action
 *     known to the agents that have it in their scope. Scopes can contain
 *     agents that are not graph (radio) neighbours when elimination added fill
 *     edges; on a tree order every scope is a single neighbour.
 *
 * Table layout. A table over a scope (a bitmask of agent ids) has
 * VE_ACTIONS^|scope| entries, indexed in mixed radix over the scope's agents
 * in ascending id order with the LOWEST id LEAST significant:
 *   index = sum_k a[i_k] * VE_ACTIONS^k,  i_0 < i_1 < ... the agents of scope.
 * Messages, best-response tables and joint-action indices all use it, so an
 * index means the same on every mote.
 *
 * Numbers. Payoffs are int16 (any Q format; VE only adds and compares). Sums
 * are formed in int32 and the maximum is found on the exact int32 sums, so the
 * best-response choice of one step is exact; only the stored message entry is
 * saturated to [-32767, 32767] (fix_sat16). A saturated message can make a
 * later agent choose wrongly, so keep |sum of all local terms| <= 32767, e.g.
 * by scaling the tables. FIX16_UNVISITED (-32768) in a table is taken at face
 * value. Ties go to the LOWEST action, so every agent reconstructs the same
 * joint action from the same tables.
 *
 * Plain C99, static inline, no malloc, no float, no 64-bit arithmetic: serves
 * nesC modules on the mote and the host simulator alike. Indices are uint16_t:
 * VE_MAX_TABLE must not exceed 65535.
 */
#ifndef DRL_VARIABLE_ELIMINATION_H
#define DRL_VARIABLE_ELIMINATION_H

#include <stdint.h>

#include "../FixedPoint.h"

#ifndef VE_ACTIONS
#define VE_ACTIONS 3
#endif

/* Scopes and adjacency are uint8_t bitmasks, bit i is agent i, so this is
 * fixed at 8 (not overridable). */
#define VE_MAX_AGENTS 8

/* Entries of a message / best-response table: VE_ACTIONS^width of the plan.
 * 27 = 3^3 covers width 3 with three actions; raise it for wider plans
 * (a plan's <prefix>_MAX_TABLE says how much is needed). */
#ifndef VE_MAX_TABLE
#define VE_MAX_TABLE 27
#endif

#if VE_ACTIONS < 1 || VE_ACTIONS > 255
#error "VE_ACTIONS must be in 1..255"
#endif
#if VE_MAX_TABLE < 1 || VE_MAX_TABLE > 65535
#error "VE_MAX_TABLE must be in 1..65535"
#endif

/* Recipient of a root: nobody. */
#define VE_NO_AGENT 0xFF

/* Precondition checks in ve_eliminate compile to nothing unless the build
 * defines VE_ASSERT (the host tests use assert()); a mote has nowhere to
 * report them and no flash to spare. */
#ifndef VE_ASSERT
#define VE_ASSERT(cond) ((void)0)
#endif

/* A conditional-payoff message: table over the agents of scope (layout above). */
typedef struct {
  uint8_t scope;
  int16_t table[VE_MAX_TABLE];
} ve_msg_t;

/* Number of agents in a scope. */
static inline uint8_t ve_popcount(uint8_t m)
{
  uint8_t c = 0;
  while (m) {
    m = (uint8_t)(m & (m - 1u)); /* clears the lowest set bit */
    c++;
  }
  return c;
}

/* Entries of a table over scope: VE_ACTIONS^|scope|. Saturates at 65535 so an
 * oversized scope is detected by comparing with VE_MAX_TABLE, never wraps. */
static inline uint16_t ve_table_size(uint8_t scope)
{
  uint16_t size = 1;
  for (; scope; scope = (uint8_t)(scope & (scope - 1u))) {
    if (size > 65535u / VE_ACTIONS)
      return 65535u;
    size = (uint16_t)(size * VE_ACTIONS);
  }
  return size;
}

/* Index of the assignment joint[] (actions indexed by agent id; only the
 * agents in scope are read) in a table over scope. Horner's rule from the
 * highest id down makes the lowest id least significant. */
static inline uint16_t ve_index(uint8_t scope, const uint8_t *joint)
{
  /* The mask is shifted past a fixed top bit rather than tested with
   * 1 << i: the AVR has no barrel shifter, so a variable shift is a loop.
   * It also stops as soon as no lower agent is left. */
  uint16_t idx = 0;
  uint8_t i = VE_MAX_AGENTS;
  for (; scope; scope = (uint8_t)(scope << 1)) {
    i--;
    if (scope & 0x80u)
      idx = (uint16_t)(idx * VE_ACTIONS + joint[i]);
  }
  return idx;
}

/* How far the index of a table over scope moves when agent's action grows by
 * one: VE_ACTIONS^(agents of scope below agent); 0 if agent is not in scope,
 * so a table that does not depend on agent is read at the same entry for
 * every action of agent. */
static inline uint16_t ve_stride(uint8_t scope, uint8_t agent)
{
  if (!(scope & (1u << agent)))
    return 0;
  return ve_table_size((uint8_t)(scope & ((1u << agent) - 1u)));
}

/* Inverse of ve_index: writes the actions of the agents in scope into
 * joint[] (other entries untouched). */
static inline void ve_unindex(uint8_t scope, uint16_t idx, uint8_t *joint)
{
  uint8_t i;
  for (i = 0; scope; i++, scope = (uint8_t)(scope >> 1))
    if (scope & 1u) {
      joint[i] = (uint8_t)(idx % VE_ACTIONS);
      idx = (uint16_t)(idx / VE_ACTIONS);
    }
}

/* 1 when the inputs of ve_eliminate meet its preconditions, else 0: self is
 * an agent and not in scope; the table fits VE_MAX_TABLE; every owned pair's
 * other agent is in scope (ascending, no repeats); there are at most
 * VE_MAX_AGENTS incoming messages and each one's scope is a subset of
 * scope + self (messages from the plan's senders always are). */
static inline uint8_t ve_inputs_ok(uint8_t self, uint8_t scope, const uint8_t *pair_other,
                                   uint8_t n_pairs, const ve_msg_t *in, uint8_t n_in)
{
  uint8_t k, prev = 0, allowed;
  if (self >= VE_MAX_AGENTS || (scope & (1u << self)) || ve_table_size(scope) > VE_MAX_TABLE)
    return 0;
  allowed = (uint8_t)(scope | (1u << self));
  for (k = 0; k < n_pairs; k++) {
    uint8_t o = pair_other[k];
    if (o >= VE_MAX_AGENTS || !(scope & (1u << o)) || (k > 0 && o <= prev))
      return 0;
    prev = o;
  }
  if (n_in > VE_MAX_AGENTS)
    return 0;
  for (k = 0; k < n_in; k++)
    if (in[k].scope & (uint8_t)~allowed)
      return 0;
  return 1;
}

/* One agent's elimination step. For every assignment x of the agents in
 * scope:
 *   out->table[x] = max over a_self of  unary[a_self]
 *                     + sum_k pair[k][a_self][x(pair_other[k])]
 *                     + sum_m in[m].table[(x, a_self) restricted to in[m].scope]
 *   br[x]         = the maximizing a_self, the lowest one on ties.
 * self:       this agent's id (not in scope).
 * scope:      the plan's scope of self, the later-eliminated agents the
 *             bucket depends on; 0 for a root, giving one entry.
 * unary:      VE_ACTIONS entries, or NULL for none.
 * pair:       one table per owned edge, indexed [a_self][a_other].
 * pair_other: the other agent of each owned edge, ascending, each in scope.
 * in:         the messages received from the senders (any order, at most
 *             VE_MAX_AGENTS); each scope a subset of scope + self.
 * out:        the message for the recipient (out->scope is set to scope);
 *             must not alias in[].
 * br:         VE_ACTIONS^|scope| bytes (<= VE_MAX_TABLE), kept by the agent
 *             for ve_best_response.
 * The work is |table| * VE_ACTIONS * (n_pairs + n_in) additions. Measured
 * at 7.3728 MHz (simavr, avr-gcc -Os, 3 actions): a tree leaf about 1,400
 * cycles (0.2 ms), a tree node with three children 3,900 (0.5 ms), a
 * width-3 step with 3 owned edges and 3 messages 42,600 (5.8 ms). */
static inline void ve_eliminate(uint8_t self, uint8_t scope, const int16_t *unary,
                                const int16_t (*pair)[VE_ACTIONS][VE_ACTIONS],
                                const uint8_t *pair_other, uint8_t n_pairs,
                                const ve_msg_t *in, uint8_t n_in, ve_msg_t *out, uint8_t *br)
{
  /* Actions of the scope's agents for the current entry x. self stays 0, so
   * ve_index gives each message's entry for a_self = 0, and adding the
   * message's stride of self steps through a_self = 1, 2, ... Hoisting the
   * index out of the loop over a_self halved the time of a message-heavy
   * step on the mote. */
  uint8_t joint[VE_MAX_AGENTS] = {0};
  uint16_t at[VE_MAX_AGENTS], step[VE_MAX_AGENTS];
  uint16_t size = ve_table_size(scope), x;
  uint8_t a, k, i, m;

  VE_ASSERT(ve_inputs_ok(self, scope, pair_other, n_pairs, in, n_in));
  if (n_in > VE_MAX_AGENTS) /* never with a plan (at most n - 1 senders); keeps at[] in bounds */
    n_in = VE_MAX_AGENTS;
  for (k = 0; k < n_in; k++)
    step[k] = ve_stride(in[k].scope, self);
  out->scope = scope;
  for (x = 0; x < size; x++) {
    int32_t best = 0;
    uint8_t best_a = 0;
    for (k = 0; k < n_in; k++)
      at[k] = ve_index(in[k].scope, joint);
    for (a = 0; a < VE_ACTIONS; a++) {
      int32_t sum = unary ? unary[a] : 0;
      for (k = 0; k < n_pairs; k++)
        sum += pair[k][a][joint[pair_other[k]]];
      for (k = 0; k < n_in; k++) {
        sum += in[k].table[at[k]];
        at[k] = (uint16_t)(at[k] + step[k]);
      }
      /* Strictly greater: the first (lowest) maximizing action wins. */
      if (a == 0 || sum > best) {
        best = sum;
        best_a = a;
      }
    }
    out->table[x] = fix_sat16(best);
    br[x] = best_a;
    /* Next x: odometer over the scope, lowest id turning fastest, which is
     * exactly how the index counts. */
    for (i = 0, m = scope; m; i++, m = (uint8_t)(m >> 1))
      if (m & 1u) {
        if (++joint[i] < VE_ACTIONS)
          break;
        joint[i] = 0;
      }
  }
}

/* Back-substitution: this agent's action once the actions of the agents in its
 * scope are fixed. br is the table ve_eliminate filled; joint[] holds actions
 * indexed by agent id (only the agents of scope are read). For a root
 * (scope 0) it returns br[0]. */
static inline uint8_t ve_best_response(uint8_t scope, const uint8_t *br, const uint8_t *joint)
{
  return br[ve_index(scope, joint)];
}

#endif
