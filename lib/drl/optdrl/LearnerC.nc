#include "Drl.h"
#include "Checkpoint.h"

/* DRL=optdrl. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components OptDRLP, MainC;
  components new ExplorationC(OPT_Q_FRAC) as Exploration;
  components RewardC as Reward;
  Learner = OptDRLP;
  OptDRLP.RewardSource -> Reward;
  OptDRLP.Exploration -> Exploration;
  MainC.SoftwareInit -> OptDRLP;

  components CheckpointC;
  CheckpointC.Snapshot[unique(UQ_CHECKPOINT_SNAPSHOT)] -> OptDRLP;
}
