#include "Drl.h"

/* The reward source DRL_REWARD names: the global reward (GlobalRewardC, by
 * messaging) or the mote's own (LocalRewardC). */
configuration RewardC {
  provides interface RewardSource;
}
implementation {
#if DRL_REWARD == DRL_REWARD_GLOBAL
  components GlobalRewardC as Source;
#else
  components LocalRewardC as Source;
#endif
  RewardSource = Source;
}
