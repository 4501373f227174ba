configuration PlatformLedsC {
  provides interface GeneralIO as Led0;
  provides interface GeneralIO as Led1;
  provides interface GeneralIO as Led2;
  uses interface Init;
}
implementation {
  components SimLedPinsP, PlatformC;

  Led0 = SimLedPinsP.Pin[0];
  Led1 = SimLedPinsP.Pin[1];
  Led2 = SimLedPinsP.Pin[2];
  PlatformC.LedsInit = Init;
}
