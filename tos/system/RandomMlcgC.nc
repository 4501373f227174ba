/* The application's Park-Miller generator (RandomMlcgP), one per mote. */
configuration RandomMlcgC {
  provides interface Init;
  provides interface ParameterInit<uint16_t> as SeedInit;
  provides interface Random;
}
implementation {
  components new RandomMlcgP() as Generator;

  Init = Generator;
  SeedInit = Generator;
  Random = Generator;
}
