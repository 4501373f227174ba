/* Turns the radio on for RADIO_ON_MS and Led0 on for LED_ON_MS after boot,
 * then everything off, so the energy ledger can be checked by arithmetic. */
configuration TestEnergyAppC { }
implementation {
  components MainC, TestEnergyC, LedsC, ActiveMessageC;
  components new TimerMilliC() as RadioTimer, new TimerMilliC() as LedTimer;

  TestEnergyC.Boot -> MainC;
  TestEnergyC.Leds -> LedsC;
  TestEnergyC.RadioControl -> ActiveMessageC;
  TestEnergyC.RadioTimer -> RadioTimer;
  TestEnergyC.LedTimer -> LedTimer;
}
