/* ActivityTime on the Mica2, measured by the mote itself: the CPU's awake
 * time on Timer3 (which this takes over), from the sleeps McuSleepC makes
 * and the wake-ups of the radio's byte interrupt; the CC1000's receive and
 * transmit time from its state changes, on the millisecond counter. See
 * ActivityTimeP. */
configuration ActivityTimeC {
  provides interface ActivityTime;
}
implementation {
  components ActivityTimeP, McuSleepC, HplCC1000SpiP, HplCC1000RssiP, CC1000ControlP, HilTimerMilliC, MainC;

  ActivityTime = ActivityTimeP;
  McuSleepC.McuActivity -> ActivityTimeP;
  HplCC1000SpiP.McuActivity -> ActivityTimeP;
  HplCC1000RssiP.McuActivity -> ActivityTimeP;
  ActivityTimeP.RadioActivity -> CC1000ControlP;
  ActivityTimeP.LocalTime -> HilTimerMilliC;
  ActivityTimeP.Boot -> MainC;
}
