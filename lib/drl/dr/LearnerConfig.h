#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* Distributed Reward (Schneider, Wong, Moore and Riedmiller 1999; section 4.2
 * of the algorithms reference): Q-learning on the mote's own state and action
 * with r'_i = sum over j in N+(i) of f(i,j) r_j, the neighbourhood being the
 * setting's coordination graph and f as DRL_WEIGHTS says (default: 1/|N+(j)|,
 * which keeps the sum of all r' equal to the global reward). Messages per
 * iteration: one broadcast by each mote that has neighbours. A neighbour's
 * reward that does not come within DRL_EXCHANGE_TIMEOUT_MS is replaced by its
 * last one heard (counted as missed): the update always happens. */
#define DRL_NAME "dr"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 3
#define DRL_TITLE "DR"
#define DRL_VALUE_TABLES "QTableC.q"
#define DRL_OTHER_TABLES "QLearnerP.visits"
#define DRL_MESSAGES "reward:linked"
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_ALPHA_SHIFT epsilon:DRL_EPSILON_FLOOR16"
#define DRL_MESSAGE_KINDS 1
#define DRL_KIND_REWARD 0

/* |r'| is at most the sum of |N+(i)| local rewards, each weighted by <= 1. */
#define DR_REWARD_BOUND (DRL_AGENTS * DRL_ABS_MAX(DRL_LOCAL_REWARD_MIN, DRL_LOCAL_REWARD_MAX))
#define DR_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(DR_REWARD_BOUND))

#endif
