/* The default random number generator, seeded at software init. */
configuration RandomC {
  provides interface Init;
  provides interface ParameterInit<uint16_t> as SeedInit;
  provides interface Random;
}
implementation {
  components RandomMlcgC, MainC;

  MainC.SoftwareInit -> RandomMlcgC;
  Init = RandomMlcgC;
  SeedInit = RandomMlcgC;
  Random = RandomMlcgC;
}
