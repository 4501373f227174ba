#include "Drl.h"
#include "Exploration.h"

#if DRL_EXPLORATION != DRL_EPSILON_GREEDY
#error "wolf: its greedy action is not the argmax of a row of values, so it explores epsilon-greedily only (DRL_EXPLORATION)"
#endif

module WoLFP @safe() {
  provides interface Init;
  provides interface Learner;
  provides interface Snapshot;
  uses interface RewardSource;
  uses interface Random;
  uses interface ActionSelection as Exploration;
}
implementation {
  enum { CERTAIN = 65535U };
  int16_t q[DRL_STATES][DRL_ACTIONS];
  uint16_t pi[DRL_STATES][DRL_ACTIONS];
  uint16_t avg[DRL_STATES][DRL_ACTIONS];
  uint16_t visitsOfState[DRL_STATES];
  uint8_t visits[DRL_STATES][DRL_ACTIONS];
  uint8_t state, action, nextState;

  /* Uniform probabilities summing to CERTAIN (65535, probability 1) exactly. */
  void uniform(uint16_t* p) {
    uint8_t a;
    uint16_t share = CERTAIN / DRL_ACTIONS, sum = 0;
    for (a = 1; a < DRL_ACTIONS; a++) {
      p[a] = share;
      sum += share;
    }
    p[0] = CERTAIN - sum;
  }

  command error_t Init.init() {
    uint8_t s;
    for (s = 0; s < DRL_STATES; s++) {
      uniform(pi[s]);
      uniform(avg[s]);
    }
    return SUCCESS;
  }

  uint8_t mostLikely(uint8_t s) {
    uint8_t a, best = (uint8_t)(TOS_NODE_ID % DRL_ACTIONS);
    for (a = 0; a < DRL_ACTIONS; a++)
      if (pi[s][a] > pi[s][best])
        best = a;
    return best;
  }

  command uint8_t Learner.choose(uint8_t s) {
    uint8_t played = drl_sample_weighted(pi[s], DRL_ACTIONS, call Random.rand16());
    state = s;
    action = (uint8_t)call Exploration.explore(played, DRL_ACTIONS);
    return action;
  }

  command uint8_t Learner.greedy(uint8_t s) {
    return mostLikely(s);
  }

  command error_t Learner.evaluate(uint32_t iteration, uint8_t step, uint8_t s) {
    return EALREADY;
  }

  command error_t Learner.learn(uint32_t iteration, uint8_t s, int32_t r) {
    nextState = s;
    return call RewardSource.collect((uint16_t)iteration, r);
  }

  /* sum_a p(a) Q(s,a), with p in Q0.16 taken at 12 bits so that the sum of
   * three products stays inside int32. */
  int32_t expected(const uint16_t* p, uint8_t s) {
    int32_t sum = 0;
    uint8_t a;
    for (a = 0; a < DRL_ACTIONS; a++)
      sum += (int32_t)(p[a] >> 4) * q[s][a];
    return sum;
  }

  void climb(uint8_t s) {
    uint8_t a, greedy = fix_argmax(q[s], DRL_ACTIONS, (uint8_t)TOS_NODE_ID);
    uint16_t delta = expected(pi[s], s) > expected(avg[s], s) ? DRL_WOLF_DELTA_WIN16 : DRL_WOLF_DELTA_LOSE16;
    uint16_t step = delta / (DRL_ACTIONS - 1), given = 0;
    for (a = 0; a < DRL_ACTIONS; a++) {
      uint16_t d;
      if (a == greedy)
        continue;
      d = pi[s][a] < step ? pi[s][a] : step;
      pi[s][a] -= d;
      given += d;
    }
    pi[s][greedy] += given;
  }

  void average(uint8_t s) {
    uint8_t a;
    if (visitsOfState[s] < 0xffff)
      visitsOfState[s]++;
    for (a = 0; a < DRL_ACTIONS; a++) {
      int32_t diff = (int32_t)pi[s][a] - avg[s][a];
      avg[s][a] = (uint16_t)((int32_t)avg[s][a] + diff / visitsOfState[s]);
    }
  }

  event void RewardSource.collected(int32_t reward256) {
    int16_t r = fix_from_int(reward256, WOLF_Q_FRAC - 8);
    int16_t* v = &q[state][action];
    *v = fix_q_update(*v, r, fix_max(q[nextState], DRL_ACTIONS), DRL_GAMMA16,
                      drl_visit_shift(&visits[state][action]));
    average(state);
    climb(state);
    call Exploration.step();
    signal Learner.learnt(SUCCESS);
  }

  /* What a checkpoint keeps: the learnt variables. */
  command void* Snapshot.region(uint8_t part, uint16_t* size) {
    switch (part) {
    case 0: *size = sizeof q; return q;
    case 1: *size = sizeof pi; return pi;
    case 2: *size = sizeof avg; return avg;
    case 3: *size = sizeof visitsOfState; return visitsOfState;
    case 4: *size = sizeof visits; return visits;
    default: return NULL;
    }
  }
}
