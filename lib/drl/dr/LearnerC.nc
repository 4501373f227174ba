#include "Drl.h"

/* DRL=dr: Q-learners on their neighbourhood's weighted rewards. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components new QLearnerC(DR_Q_FRAC) as DR, NeighbourRewardC;
  Learner = DR;
  DR.RewardSource -> NeighbourRewardC;
}
