#include "TestLearnerReplay.h"
#include "Drl.h"

/* Every iteration: choose in the current state, then learn from the next
 * state and a reward drawn from a xorshift generator with a fixed seed. The
 * random generator is reseeded with the same seed on every platform, so the
 * learner explores alike. The radio stays off: the CC1000's CSMA draws its
 * backoffs from the same generator on the Mica2 (the simulator's radio does
 * not), and a learner that messages its neighbours then explored
 * differently on the two. With the radio off its sends fail at once and it
 * waits out its timeouts, alike on both. */
module ReplayP @safe() {
  uses {
    interface Boot;
    interface Learner;
    interface ParameterInit<uint16_t> as SeedInit;
    interface SplitControl as SerialControl;
    interface AMSend as DoneSend;
    interface Leds;
  }
}
implementation {
  /* Set at boot: the simulator keeps no initial values of module
   * variables (nesC's -fnesc-simulate drops them). */
  uint32_t rng, t, hash, failed;
  uint8_t state;
  message_t doneMsg;

  task void step();

  uint32_t next() {
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
  }

  event void Boot.booted() {
    rng = REPLAY_SEED;
    hash = 2166136261UL;
    call SeedInit.init(REPLAY_SEED);
    call SerialControl.start();
  }

  event void SerialControl.startDone(error_t err) { post step(); }
  event void SerialControl.stopDone(error_t err) { }

  task void step() {
    uint8_t action, nextState;
    int32_t reward;
    uint32_t x;
    if (t == REPLAY_ITERATIONS) {
      replay_done_t* m = call DoneSend.getPayload(&doneMsg, sizeof(replay_done_t));
      if (m == NULL)
        return;
      m->iterations = t;
      m->actions_hash = hash;
      m->failed = failed;
      call DoneSend.send(AM_BROADCAST_ADDR, &doneMsg, sizeof(replay_done_t));
      return;
    }
    action = call Learner.choose(state);
    call Learner.greedy(state);
    hash = (hash ^ action) * 16777619UL;
    x = next();
    nextState = (uint8_t)(x % DRL_STATES);
    reward = DRL_LOCAL_REWARD_MIN + (int32_t)((x >> 8) % (uint32_t)(DRL_LOCAL_REWARD_MAX - DRL_LOCAL_REWARD_MIN + 1));
    state = nextState;
    if (call Learner.learn(t++, nextState, reward) != SUCCESS) {
      failed++;
      post step();
    }
  }

  event void Learner.learnt(error_t result) {
    if (result != SUCCESS)
      failed++;
    post step();
  }

  event void DoneSend.sendDone(message_t* msg, error_t err) {
    call Leds.set(LEDS_LED1);
  }
}
