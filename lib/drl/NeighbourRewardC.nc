#include "DrlMessages.h"

/* Schneider et al.'s distributed reward: r'_i = sum over j in N+(i) of
 * f(i,j) r_j, N+(i) being i and its neighbours in the coordination graph.
 * The weights follow DRL_WEIGHTS (Drl.h). A mote with no neighbours sends
 * nothing and learns from its own reward. A missing neighbour's reward is its
 * last one heard (0 before any), counted as missed. */
configuration NeighbourRewardC {
  provides interface RewardSource;
}
implementation {
  components NeighbourRewardP, new ExchangeC(AM_DRL_REWARD, DRL_KIND_REWARD) as Rewards;
  RewardSource = NeighbourRewardP;
  NeighbourRewardP.Exchange -> Rewards;
}
