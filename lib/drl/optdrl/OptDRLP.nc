#include "Drl.h"
#include "Exploration.h"

#if DRL_EXPLORATION != DRL_EPSILON_GREEDY
#error "optdrl: its greedy action is not the argmax of a row of values, so it explores epsilon-greedily only (DRL_EXPLORATION)"
#endif

module OptDRLP @safe() {
  provides interface Init;
  provides interface Learner;
  provides interface Snapshot;
  uses interface RewardSource;
  uses interface ActionSelection as Exploration;
}
implementation {
  int16_t q[DRL_STATES][DRL_ACTIONS];
  uint8_t policy[DRL_STATES];
  uint8_t state, action, nextState;

  /* The lower bound of returns, R_min / (1 - gamma), in value units. */
  int16_t lowerBound() {
    if (DRL_REWARD_MIN >= 0)
      return 0;
    return fix_from_int(-DRL_VALUE_BOUND(-(int32_t)DRL_REWARD_MIN), OPT_Q_FRAC);
  }

  command error_t Init.init() {
    uint8_t s, a;
    for (s = 0; s < DRL_STATES; s++) {
      for (a = 0; a < DRL_ACTIONS; a++)
        q[s][a] = lowerBound();
      /* pi_0 is arbitrary: rotated by the mote's id, never action 0 for all. */
      policy[s] = (uint8_t)(TOS_NODE_ID % DRL_ACTIONS);
    }
    return SUCCESS;
  }

  command uint8_t Learner.choose(uint8_t s) {
    state = s;
    action = (uint8_t)call Exploration.explore(policy[s], DRL_ACTIONS);
    return action;
  }

  command uint8_t Learner.greedy(uint8_t s) {
    return policy[s];
  }

  command error_t Learner.evaluate(uint32_t iteration, uint8_t step, uint8_t s) {
    return EALREADY;
  }

  command error_t Learner.learn(uint32_t iteration, uint8_t s, int32_t r) {
    nextState = s;
    return call RewardSource.collect((uint16_t)iteration, r);
  }

  event void RewardSource.collected(int32_t reward256) {
    int16_t r = fix_from_int(reward256, OPT_Q_FRAC - 8);
    int16_t before = fix_max(q[state], DRL_ACTIONS);
    int16_t target = fix_sat16((int32_t)r + fix_mul_q16_floor(fix_max(q[nextState], DRL_ACTIONS), DRL_GAMMA16));
    if (target > q[state][action])
      q[state][action] = target;
    if (fix_max(q[state], DRL_ACTIONS) > before)
      policy[state] = action;
    call Exploration.step();
    signal Learner.learnt(SUCCESS);
  }

  /* What a checkpoint keeps: the learnt variables. */
  command void* Snapshot.region(uint8_t part, uint16_t* size) {
    switch (part) {
    case 0: *size = sizeof q; return q;
    case 1: *size = sizeof policy; return policy;
    default: return NULL;
    }
  }
}
