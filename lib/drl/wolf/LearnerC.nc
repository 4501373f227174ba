#include "Drl.h"
#include "Checkpoint.h"

/* DRL=wolf. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components WoLFP, RandomC, MainC;
  components new ExplorationC(WOLF_Q_FRAC) as Exploration;
  components RewardC as Reward;
  Learner = WoLFP;
  WoLFP.RewardSource -> Reward;
  WoLFP.Random -> RandomC;
  WoLFP.Exploration -> Exploration;
  MainC.SoftwareInit -> WoLFP;

  components CheckpointC;
  CheckpointC.Snapshot[unique(UQ_CHECKPOINT_SNAPSHOT)] -> WoLFP;
}
