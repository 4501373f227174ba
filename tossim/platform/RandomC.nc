/* In the simulator each mote's generator is seeded from the run's seed and the
 * mote's id, so a different seed gives every mote a different sequence. */
configuration RandomC {
  provides interface Init;
  provides interface ParameterInit<uint16_t> as SeedInit;
  provides interface Random;
}
implementation {
  components RandomMlcgC, SimRandomSeedP, MainC;

  MainC.SoftwareInit -> SimRandomSeedP;
  SimRandomSeedP.SeedInit -> RandomMlcgC;
  Init = SimRandomSeedP;
  SeedInit = RandomMlcgC;
  Random = RandomMlcgC;
}
