/* Park-Miller minimal standard generator, x' = 16807 x mod (2^31 - 1), with
 * Carta's 32-bit reduction so an 8-bit MCU needs no 64-bit multiply. The
 * default seed is TOS_NODE_ID + 1, so motes draw different sequences. */
module RandomMlcgC @safe() {
  provides interface Init;
  provides interface ParameterInit<uint16_t> as SeedInit;
  provides interface Random;
}
implementation {
  enum { MODULUS = 0x7fffffffUL };

  uint32_t seed;

  command error_t SeedInit.init(uint16_t s) {
    atomic seed = (uint32_t)s + 1;
    return SUCCESS;
  }

  command error_t Init.init() {
    return call SeedInit.init(TOS_NODE_ID);
  }

  async command uint32_t Random.rand32() {
    uint32_t lo, hi;
    atomic {
      lo = 16807UL * (seed & 0xffff);
      hi = 16807UL * (seed >> 16);
      lo += (hi & 0x7fff) << 16;
      if (lo > MODULUS)
        lo = (lo & MODULUS) + 1;
      lo += hi >> 15;
      if (lo > MODULUS)
        lo = (lo & MODULUS) + 1;
      seed = lo;
    }
    return lo;
  }

  async command uint16_t Random.rand16() {
    return (uint16_t)call Random.rand32();
  }
}
