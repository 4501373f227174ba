#include "Drl.h"

/* DRL=wolf. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components WoLFP, RandomC, MainC;
#if DRL_REWARD == DRL_REWARD_GLOBAL
  components GlobalRewardC as Reward;
#else
  components LocalRewardC as Reward;
#endif
  Learner = WoLFP;
  WoLFP.RewardSource -> Reward;
  WoLFP.Random -> RandomC;
  MainC.SoftwareInit -> WoLFP;
}
