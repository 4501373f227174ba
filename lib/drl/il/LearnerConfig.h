#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* Independent Q-learners (Claus and Boutilier 1998, section 3.1 of the
 * algorithms reference): each mote runs Watkins's Q-learning on its own state
 * and action with its own local reward. No messages. */
#define DRL_NAME "il"
#define DRL_MESSAGE_KINDS 0

#define IL_REWARD_BOUND DRL_ABS_MAX(DRL_LOCAL_REWARD_MIN, DRL_LOCAL_REWARD_MAX)
#define IL_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(IL_REWARD_BOUND))

#endif
