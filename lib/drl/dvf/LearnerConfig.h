#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* Distributed Value Function (Schneider, Wong, Moore and Riedmiller 1999;
 * section 4.3 of the algorithms reference), in its Q form:
 *   Q_i(s_i,a_i) += alpha (r_i + gamma sum_{j in N+(i)} f(i,j) V_j(s'_j) - Q_i(s_i,a_i))
 * with V_j(s'_j) = max_b Q_j(s'_j, b) and f as DRL_WEIGHTS says (default
 * 1/|N+(j)|, each mote's value split over its neighbourhood). Messages per
 * iteration: one broadcast of V by each mote that has neighbours (its reward
 * is not sent). A neighbour's value that does not come within
 * DRL_EXCHANGE_TIMEOUT_MS is replaced by the last one heard from it (counted
 * as missed): the update always happens. */
#define DRL_NAME "dvf"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 4
#define DRL_TITLE "DVF"
#define DRL_VALUE_TABLES "QTableC.q"
#define DRL_OTHER_TABLES "DVFP.visits"
#define DRL_MESSAGES "value:linked"
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_ALPHA_SHIFT epsilon:DRL_EPSILON_FLOOR16"
#define DRL_MESSAGE_KINDS 1
#define DRL_KIND_VALUE 0

/* Q_i is about r_i plus gamma times a weighted sum of up to DRL_AGENTS values. */
#define DVF_REWARD_BOUND (DRL_AGENTS * DRL_ABS_MAX(DRL_LOCAL_REWARD_MIN, DRL_LOCAL_REWARD_MAX))
#define DVF_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(DVF_REWARD_BOUND))

#endif
