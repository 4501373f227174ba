#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* Independent Q-learners (Claus and Boutilier 1998, section 3.1 of the
 * algorithms reference): each mote runs Watkins's Q-learning on its own state
 * and action with its own local reward. No messages. */
#define DRL_NAME "il"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 1
#define DRL_TITLE "IL"
#define DRL_VALUE_TABLES "QTableC.q"
#define DRL_OTHER_TABLES "QLearnerP.visits"
#define DRL_MESSAGES ""
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_ALPHA_SHIFT epsilon:DRL_EPSILON_FLOOR16"
#define DRL_MESSAGE_KINDS 0

#define IL_REWARD_BOUND DRL_ABS_MAX(DRL_LOCAL_REWARD_MIN, DRL_LOCAL_REWARD_MAX)
#define IL_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(IL_REWARD_BOUND))

#endif
