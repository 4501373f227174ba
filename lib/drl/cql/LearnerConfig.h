#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* Coordinated Q-Learning (Guestrin, Lagoudakis and Parr 2002; section 7 of
 * the algorithms reference). The global Q is a sum of local terms over the
 * coordination graph:
 *   Q(s, a) = sum_i u_i(s_i, a_i) + sum_{(i,j) in E} p_ij(s_owner, a_i, a_j)
 * each term a table (tabular linear weights) kept by one mote: u_i by i, p_ij
 * by the endpoint that variable elimination eliminates first (the plan of
 * lib/drl/ve, generated from the setting's graph at build time), conditioned
 * on that owner's own state.
 *
 * An iteration, after the room's answer (s', r_i):
 *  1. VE at s': each mote, once its senders' tables have come, eliminates
 *     itself (its terms at s' plus the tables received) and unicasts the
 *     table over its scope to its recipient (VE_UP); a root picks its action.
 *  2. Back-substitution: a mote whose action some other mote's scope holds
 *     broadcasts it (VE_DOWN), with the action it chose (explored) this
 *     iteration, once the motes of its own scope have done so. The result a*
 *     is the next greedy joint action.
 *  3. Each mote computes its part of the global TD error,
 *     delta_i = r_i + gamma Q_i(s', a*) - Q_i(s, a), Q_i being its own terms,
 *     and broadcasts it (DELTA); with all n parts, delta = sum, and every
 *     term of the joint action played moves by alpha delta.
 * Acting: epsilon-greedy (the schedule of Drl.h) around the mote's part of a*.
 *
 * Messages per iteration: VE_UP one per mote that is not a root (n minus the
 * number of connected components); VE_DOWN one per mote in some other mote's
 * scope; DELTA one per mote (n). Lost messages: a VE_UP table that has not
 * come in time counts as all zeros (the elimination goes on without it); a
 * VE_DOWN not come in time is replaced by the last action heard from that
 * mote; if any DELTA is missing the update is skipped this iteration (a
 * partial sum would be a wrong TD error). Every such case is counted as
 * missed. "In time" allows DRL_CQL_HOP_MS per message that must come first:
 * a mote k-th in the elimination order waits (k + 1) hops for its tables,
 * 2 (n - k) for the actions of its scope (the rest of the forward pass, then
 * the backward pass down to it) and n hops for the TD parts.
 *
 * alpha is constant, 2^-DRL_CQL_ALPHA_SHIFT: one update moves every term of
 * the joint action (n + |E| of them) by alpha delta, so Q moves by (n + |E|)
 * alpha delta, which must stay below delta. */
#include "VePlan.h"

#define DRL_NAME "cql"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 8
#define DRL_TITLE "CQL"
#define DRL_VALUE_TABLES "CQLP.unary CQLP.pair"
#define DRL_OTHER_TABLES ""
#define DRL_MESSAGES "ve_up:ve_senders ve_down:ve_scoped delta:motes"
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_CQL_ALPHA_SHIFT epsilon:DRL_EPSILON_FLOOR16"
#define DRL_MESSAGE_KINDS 3
#define DRL_KIND_VE_UP 0
#define DRL_KIND_VE_DOWN 1
#define DRL_KIND_DELTA 2

#ifndef DRL_CQL_ALPHA_SHIFT
#define DRL_CQL_ALPHA_SHIFT 5
#endif
#ifndef DRL_CQL_HOP_MS
#define DRL_CQL_HOP_MS 50
#endif
/* The longest wait of all (a mote first in the order that loses messages):
 * 1 + 2n + n hops, and a hop to spare: 850 ms for five motes. */
#ifndef DRL_PERIOD_MS
#define DRL_PERIOD_MS ((3 * DRL_AGENTS + 2) * DRL_CQL_HOP_MS)
#endif

/* Messages and tables sized for this setting's plan. */
#define DRL_VE_MSG_ENTRIES DRL_VE_MAX_TABLE
#define VE_MAX_TABLE DRL_VE_MAX_TABLE
/* The most edges one mote owns (at most n - 1). */
#define CQL_MAX_OWNED (DRL_AGENTS > 1 ? DRL_AGENTS - 1 : 1)

/* Sums of all terms are values of the global Q; room for twice that. */
#define CQL_REWARD_BOUND DRL_ABS_MAX(DRL_GLOBAL_REWARD_MIN, DRL_GLOBAL_REWARD_MAX)
#define CQL_Q_FRAC DRL_FRAC_FOR(2 * DRL_VALUE_BOUND(CQL_REWARD_BOUND))

#endif
