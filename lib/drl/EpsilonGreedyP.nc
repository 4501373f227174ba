#include "Drl.h"
#include "Exploration.h"

/* epsilon-greedy with an exponentially decaying epsilon; ties between greedy
 * actions are broken by the mote's id, so that motes do not coordinate on
 * action 0 by accident. */
generic module EpsilonGreedyP() @safe() {
  provides interface Init;
  provides interface ActionSelection;
  provides interface Snapshot;
  uses interface Random;
}
implementation {
  drl_decay_t decay;

  command error_t Init.init() {
    drl_epsilon_init(&decay);
    return SUCCESS;
  }

  command uint8_t ActionSelection.select(const int16_t* values, uint8_t n) {
    uint16_t eps = drl_epsilon(&decay);
    uint16_t r1 = call Random.rand16();
    uint16_t r2 = call Random.rand16();
    return drl_epsilon_greedy(values, n, eps, r1, r2, (uint8_t)TOS_NODE_ID);
  }

  command uint16_t ActionSelection.explore(uint16_t greedy, uint16_t n) {
    uint16_t eps = drl_epsilon(&decay);
    uint16_t r1 = call Random.rand16();
    uint16_t r2 = call Random.rand16();
    return r1 < eps ? drl_uniform_index16(r2, n) : greedy;
  }

  command void ActionSelection.step() {
    drl_decay_step(&decay);
  }

  command void* Snapshot.region(uint8_t part, uint16_t* size) {
    switch (part) {
    case 0: *size = sizeof decay; return &decay;
    default: return NULL;
    }
  }
}
