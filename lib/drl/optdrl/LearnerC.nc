#include "Drl.h"

/* DRL=optdrl. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components OptDRLP, RandomC, MainC;
#if DRL_REWARD == DRL_REWARD_GLOBAL
  components GlobalRewardC as Reward;
#else
  components LocalRewardC as Reward;
#endif
  Learner = OptDRLP;
  OptDRLP.RewardSource -> Reward;
  OptDRLP.Random -> RandomC;
  MainC.SoftwareInit -> OptDRLP;
}
