#include "hardware.h"

/* Platform init (TEP 107): MainC runs this first, with interrupts off. The
 * LEDs' init joins through LedsInit, so that LEDs are dark from the start. */
configuration PlatformC {
  provides interface Init;
  uses interface Init as LedsInit;
}
implementation {
  components PlatformP, HplCC1000P, HplCC1000SpiP;

  Init = PlatformP;
  LedsInit = PlatformP.LedsInit;
  PlatformP.RadioInit -> HplCC1000P.PlatformInit;
  PlatformP.RadioInit -> HplCC1000SpiP.PlatformInit;
}
