#include "hardware.h"

/* The Mica2's LEDs: red on PA2 (Led0), green on PA1 (Led1), yellow on PA0
 * (Led2), all active low; LedsP drives the levels. LedsC wires its Init
 * here, and this hands it to the platform init. */
configuration PlatformLedsC {
  provides interface GeneralIO as Led0;
  provides interface GeneralIO as Led1;
  provides interface GeneralIO as Led2;
  uses interface Init;
}
implementation {
  components PlatformC;
  components new Atm128GpioPinP(ATM128_PORTA, ATM128_DDRA, ATM128_PINA, 2) as RedPin;
  components new Atm128GpioPinP(ATM128_PORTA, ATM128_DDRA, ATM128_PINA, 1) as GreenPin;
  components new Atm128GpioPinP(ATM128_PORTA, ATM128_DDRA, ATM128_PINA, 0) as YellowPin;

  Led0 = RedPin;
  Led1 = GreenPin;
  Led2 = YellowPin;
  PlatformC.LedsInit = Init;
}
