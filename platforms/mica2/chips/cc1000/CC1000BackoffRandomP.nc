/* The CC1000 MAC's own random numbers, for its backoffs: Marsaglia's
 * xorshift32, seeded from the node id. Backoffs need spread, not quality,
 * and drawing them from RandomC would make the application's sequence (a
 * learner's exploration) depend on its radio traffic, which the simulator's
 * MAC, drawing from its own model, does not do. */
module CC1000BackoffRandomP @safe() {
  provides interface Init;
  provides interface Random;
}
implementation {
  uint32_t state;

  command error_t Init.init() {
    /* Any non-zero state; the multiplier spreads neighbouring ids apart. */
    atomic state = ((uint32_t)TOS_NODE_ID + 1) * 2654435761UL;
    return SUCCESS;
  }

  async command uint32_t Random.rand32() {
    uint32_t x;
    atomic {
      x = state;
      x ^= x << 13;
      x ^= x >> 17;
      x ^= x << 5;
      state = x;
    }
    return x;
  }

  async command uint16_t Random.rand16() {
    return (uint16_t)(call Random.rand32() >> 16);
  }
}
