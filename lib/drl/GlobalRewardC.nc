#include "DrlMessages.h"

/* The global reward R = sum of every mote's local reward: each mote
 * broadcasts its own once per iteration and adds up what it hears. A reward
 * that does not come within DRL_EXCHANGE_TIMEOUT_MS is replaced by the last
 * one heard from that mote (0 before any), and counted as missed. */
configuration GlobalRewardC {
  provides interface RewardSource;
}
implementation {
  components GlobalRewardP, new ExchangeC(AM_DRL_REWARD, DRL_KIND_REWARD) as Rewards;
  RewardSource = GlobalRewardP;
  GlobalRewardP.Exchange -> Rewards;
}
