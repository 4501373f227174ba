#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* Global Reward DRL (section 4.1 of the algorithms reference): independent
 * Q-learners on their own state and action, each learning from the global
 * reward R, which it rebuilds by adding up the local rewards every mote
 * broadcasts. Messages per iteration: one broadcast per mote (DRL_AGENTS),
 * each received by the DRL_AGENTS - 1 others (one hop: in the room every mote
 * hears every other). A reward that does not come within
 * DRL_EXCHANGE_TIMEOUT_MS is replaced by the last one heard from that mote
 * (counted as missed): the update always happens. */
#define DRL_NAME "gr"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 2
#define DRL_TITLE "GR"
#define DRL_VALUE_TABLES "QTableC.q"
#define DRL_OTHER_TABLES "QLearnerP.visits"
#define DRL_MESSAGES "reward:motes"
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_ALPHA_SHIFT epsilon:DRL_EPSILON_FLOOR16"
#define DRL_MESSAGE_KINDS 1
#define DRL_KIND_REWARD 0

#define GR_REWARD_BOUND DRL_ABS_MAX(DRL_GLOBAL_REWARD_MIN, DRL_GLOBAL_REWARD_MAX)
#define GR_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(GR_REWARD_BOUND))

#endif
