#include "Drl.h"

module NeighbourRewardP @safe() {
  provides interface RewardSource;
  uses interface Exchange;
}
implementation {
  int32_t own;

  task void alone() {
    signal RewardSource.collected(own * 256);
  }

  command error_t RewardSource.collect(uint16_t iteration, int32_t local) {
    uint8_t self = DRL_AGENT_OF_NODE(TOS_NODE_ID);
    uint8_t neighbours = drl_neighbours(self);
    own = local;
    if (neighbours == 0) {
      post alone();
      return SUCCESS;
    }
    return call Exchange.share(iteration, local, neighbours, DRL_EXCHANGE_TIMEOUT_MS);
  }

  event void Exchange.done(uint16_t iteration, const int32_t* values, uint8_t received) {
    uint8_t self = DRL_AGENT_OF_NODE(TOS_NODE_ID);
    uint8_t neighbours = drl_neighbours(self), j;
    int32_t sum = drl_weighted256(self, self, own);
    for (j = 0; j < DRL_AGENTS; j++)
      if ((neighbours >> j) & 1)
        sum += drl_weighted256(self, j, values[j]);
    signal RewardSource.collected(sum);
  }
}
