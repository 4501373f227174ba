#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* Optimistic DRL: Lauer and Riedmiller's distributed Q-learning (ICML 2000;
 * section 5 of the algorithms reference). Renaud's own variant is not known;
 * this is the original algorithm:
 *   q(s,a) <- max(q(s,a), r + gamma max_b q(s',b))       (no learning rate)
 *   pi(s) <- a only if max_b q(s,b) strictly increased     (coordination rule)
 * acting epsilon-greedily around pi (the epsilon schedule of Drl.h), greedy
 * action pi(s). q starts at the lower bound R_min / (1 - gamma) (0 when
 * rewards are never negative, as in the paper), and gamma's product is
 * floored so that q stays a lower bound of the optimistic value.
 *
 * The algorithm assumes a common reward: by default the global reward,
 * rebuilt by messaging as GR does (DRL_REWARD=DRL_REWARD_GLOBAL: one
 * broadcast per mote per iteration; a reward missing after
 * DRL_EXCHANGE_TIMEOUT_MS is the last one heard from that mote). With
 * -DDRL_REWARD=DRL_REWARD_LOCAL it uses the mote's own reward and sends
 * nothing (for games whose reward is common already). */
#define DRL_NAME "optdrl"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 5
#define DRL_TITLE "OptDRL"
#define DRL_VALUE_TABLES "OptDRLP.q"
#define DRL_OTHER_TABLES "OptDRLP.policy"
#define DRL_MESSAGES "reward:motes"
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 epsilon:DRL_EPSILON_FLOOR16"

#ifndef DRL_REWARD
#define DRL_REWARD DRL_REWARD_GLOBAL
#endif
#include "RewardChoice.h"

#define OPT_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(DRL_REWARD_BOUND))

#endif
