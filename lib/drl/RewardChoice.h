#ifndef DRL_REWARD_CHOICE_H
#define DRL_REWARD_CHOICE_H

/* For a learner that learns from either reward (its LearnerConfig.h sets the
 * default DRL_REWARD first): the message kinds that reward costs, and the
 * bounds its values are sized from. RewardC wires the matching source. */
#if DRL_REWARD == DRL_REWARD_GLOBAL
#define DRL_MESSAGE_KINDS 1
#define DRL_KIND_REWARD 0
#define DRL_REWARD_MIN DRL_GLOBAL_REWARD_MIN
#define DRL_REWARD_MAX DRL_GLOBAL_REWARD_MAX
#else
#define DRL_MESSAGE_KINDS 0
#define DRL_REWARD_MIN DRL_LOCAL_REWARD_MIN
#define DRL_REWARD_MAX DRL_LOCAL_REWARD_MAX
#endif
#define DRL_REWARD_BOUND DRL_ABS_MAX(DRL_REWARD_MIN, DRL_REWARD_MAX)

#endif
