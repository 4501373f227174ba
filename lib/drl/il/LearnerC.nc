#include "Drl.h"

/* DRL=il: independent Q-learners, each on its own local reward. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components new QLearnerC(IL_Q_FRAC) as IL, LocalRewardC;
  Learner = IL;
  IL.RewardSource -> LocalRewardC;
}
