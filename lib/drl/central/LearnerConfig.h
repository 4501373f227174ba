#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* The centralized learner, the baseline (the "centralized counterpart" of
 * section 3.3 of the algorithms reference): one Q-learner on a sink mote
 * (mote 1) over the joint state (every mote's light class) and the joint
 * action, learning from the global reward:
 *   Q(S, A) += alpha (R + gamma max_B Q(S', B) - Q(S, A))
 * with alpha from the visit count of (S, A) as QLearnerP does, and the joint
 * action chosen epsilon-greedily (the schedule of Drl.h) over all joint actions.
 *
 * An iteration, after the room's answer: every other mote unicasts its state
 * and local reward to the sink (REPORT); the sink updates, picks the joint
 * action of the next iteration and broadcasts it with the greedy one (JOINT);
 * each mote plays its own part. Messages per iteration: DRL_AGENTS - 1 reports
 * and one broadcast. A report that has not come within DRL_CENTRAL_WAIT_MS is
 * replaced by that mote's last one (counted as missed); a mote that has not
 * heard the joint action within 2 DRL_CENTRAL_WAIT_MS plays its last one again
 * (counted as missed).
 *
 * The table has (3^n)^2 entries: 59,049 (118 KB, plus as many visit counts)
 * for the 5 motes of the light grid, far beyond a Mica2's 4 KB of RAM. A
 * build for the mote stops with that message; the simulator runs it. */
#define DRL_NAME "central"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 10
#define DRL_TITLE "Central"
#define DRL_VALUE_TABLES "CentralP.q"
#define DRL_OTHER_TABLES "CentralP.visits"
#define DRL_MESSAGES "report:others joint:one"
#define DRL_MICA2 0
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_ALPHA_SHIFT epsilon:DRL_EPSILON_FLOOR16"
#define DRL_MESSAGE_KINDS 2
#define DRL_KIND_REPORT 0
#define DRL_KIND_JOINT 1

#ifndef DRL_CENTRAL_WAIT_MS
#define DRL_CENTRAL_WAIT_MS 150
#endif
#ifndef DRL_PERIOD_MS
#define DRL_PERIOD_MS 500
#endif

#define CENTRAL_POW3(n) ((n) == 1 ? 3 : (n) == 2 ? 9 : (n) == 3 ? 27 : (n) == 4 ? 81 : 243)
#define CENTRAL_JOINT CENTRAL_POW3(DRL_AGENTS)
#define CENTRAL_TABLE_BYTES ((uint32_t)CENTRAL_JOINT * CENTRAL_JOINT * 3)

#if DRL_AGENTS > 5
#error "central: the joint table is written for at most 5 motes"
#endif
#if defined(__AVR__) && DRL_AGENTS > 2
#error "central: the joint Q-table and its visit counts need (3^n)^2 x 3 bytes, 177 KB for 5 motes, far more than a Mica2's 4 KB of RAM: it runs in the simulator only (make sim DRL=central)"
#endif

#define CENTRAL_REWARD_BOUND DRL_ABS_MAX(DRL_GLOBAL_REWARD_MIN, DRL_GLOBAL_REWARD_MAX)
#define CENTRAL_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(CENTRAL_REWARD_BOUND))

#endif
