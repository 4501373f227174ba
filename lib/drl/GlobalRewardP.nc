#include "Drl.h"

module GlobalRewardP @safe() {
  provides interface RewardSource;
  uses interface Exchange;
}
implementation {
  int32_t own;

  command error_t RewardSource.collect(uint16_t iteration, int32_t local) {
    uint8_t self = DRL_AGENT_OF_NODE(TOS_NODE_ID);
    own = local;
    return call Exchange.share(iteration, local, DRL_ALL_AGENTS & ~(1 << self), DRL_EXCHANGE_TIMEOUT_MS);
  }

  event void Exchange.done(uint16_t iteration, const int32_t* values, uint8_t received) {
    uint8_t self = DRL_AGENT_OF_NODE(TOS_NODE_ID), i;
    int32_t sum = own;
    for (i = 0; i < DRL_AGENTS; i++)
      if (i != self)
        sum += values[i];
    signal RewardSource.collected(sum * 256);
  }
}
