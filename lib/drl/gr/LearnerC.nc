#include "Drl.h"

/* DRL=gr: Q-learners on the global reward. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components new QLearnerC(GR_Q_FRAC) as GR, GlobalRewardC;
  Learner = GR;
  GR.RewardSource -> GlobalRewardC;
}
