module SimRandomSeedP @safe() {
  provides interface Init;
  uses interface ParameterInit<uint16_t> as SeedInit;
}
implementation {
  command error_t Init.init() {
    return call SeedInit.init(sim_mote_seed16(TOS_NODE_ID));
  }
}
