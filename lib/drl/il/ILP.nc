#include "Drl.h"

/* Q(s,a) += alpha (r + gamma max_b Q(s',b) - Q(s,a)) on the mote's own state,
 * action and local reward; in fixed point with IL_Q_FRAC fractional bits,
 * rounded to nearest and saturated (FixedPoint.h); alpha from the pair's
 * visit count (drl_visit_shift). */
module ILP @safe() {
  provides interface Learner;
  uses interface QTable;
  uses interface ActionSelection as Exploration;
}
implementation {
  uint8_t visits[DRL_STATES][DRL_ACTIONS];
  uint8_t state, action;
  uint8_t nextState;
  int16_t reward;

  task void update() {
    int16_t q = call QTable.get(state, action);
    int16_t next = call QTable.max(nextState);
    uint8_t shift = drl_visit_shift(&visits[state][action]);
    call QTable.set(state, action, fix_q_update(q, reward, next, DRL_GAMMA16, shift));
    call Exploration.step();
    signal Learner.learnt(SUCCESS);
  }

  command uint8_t Learner.choose(uint8_t s) {
    state = s;
    action = call Exploration.select(call QTable.row(s), DRL_ACTIONS);
    return action;
  }

  command uint8_t Learner.greedy(uint8_t s) {
    return call QTable.argmax(s);
  }

  command error_t Learner.learn(uint8_t s, int32_t r) {
    nextState = s;
    reward = fix_from_int(r, IL_Q_FRAC);
    post update();
    return SUCCESS;
  }
}
