#include "Drl.h"

configuration ILC {
  provides interface Learner;
}
implementation {
  components ILP, MainC;
  components new QTableC(DRL_STATES, DRL_ACTIONS, 0) as Q;
  components new ExplorationC(IL_Q_FRAC) as Exploration;

  Learner = ILP;
  ILP.QTable -> Q;
  ILP.Exploration -> Exploration;
  MainC.SoftwareInit -> Q;
}
