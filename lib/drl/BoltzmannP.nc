#include "Drl.h"
#include "Exploration.h"

/* Boltzmann exploration, exp by the lookup table in flash. The temperature,
 * in reward units, decays every iteration from START towards FLOOR by
 * DECAY32 (Q0.32); its inverse (one 32-bit division) is recomputed every
 * RECOMPUTE iterations only. */
generic module BoltzmannP(int8_t VALUE_FRAC, uint32_t START, uint32_t FLOOR, uint32_t DECAY32) @safe() {
  provides interface Init;
  provides interface ActionSelection;
  provides interface Snapshot;
  uses interface Random;
}
implementation {
  enum { RECOMPUTE = 16 };
  drl_decay_t decay;
  drl_boltzmann_t policy;
  uint8_t sinceRecompute;

  /* Reward units to the values' units, before the schedule, so the
   * temperature moves smoothly to its floor instead of in whole reward units. */
  uint32_t fixedUnits(uint32_t t) {
    return VALUE_FRAC >= 0 ? t << VALUE_FRAC : t >> (0 - VALUE_FRAC);   /* not -VALUE_FRAC: nesC pastes a negative argument as "-1" */
  }

  void setTemperature() {
    uint32_t t = drl_decay_value(&decay, fixedUnits(START), fixedUnits(FLOOR));
    drl_boltzmann_set_temperature(&policy, t > 0 ? t : 1);
  }

  command error_t Init.init() {
    drl_decay_init32(&decay, DECAY32);
    sinceRecompute = 0;
    setTemperature();
    return SUCCESS;
  }

  command uint8_t ActionSelection.select(const int16_t* values, uint8_t n) {
    return drl_boltzmann_pick(&policy, values, n, call Random.rand16());
  }

  /* Boltzmann needs values to weigh: the learners that call this refuse a
   * Boltzmann build at compile time (an #error on DRL_EXPLORATION). */
  command uint16_t ActionSelection.explore(uint16_t greedy, uint16_t n) {
    return greedy;
  }

  command void ActionSelection.step() {
    drl_decay_step(&decay);
    if (++sinceRecompute == RECOMPUTE) {
      sinceRecompute = 0;
      setTemperature();
    }
  }

  /* What a checkpoint keeps: the learnt variables. */
  command void* Snapshot.region(uint8_t part, uint16_t* size) {
    switch (part) {
    case 0: *size = sizeof decay; return &decay;
    case 1: *size = sizeof policy; return &policy;
    case 2: *size = sizeof sinceRecompute; return &sinceRecompute;
    default: return NULL;
    }
  }
}
