#include "SerialCounter.h"

/* Sends serial_counter_msg 0, 1, 2, ... over the serial AM stack on a timer,
 * and shows the counter's low bits on the LEDs. */
configuration SerialCounterAppC { }
implementation {
  components MainC, SerialCounterC as App, LedsC;
  components new TimerMilliC() as SendTimer;
  components SerialActiveMessageC, new SerialAMSenderC(AM_SERIAL_COUNTER_MSG);

  App.Boot -> MainC;
  App.Leds -> LedsC;
  App.SendTimer -> SendTimer;
  App.SerialControl -> SerialActiveMessageC;
  App.AMSend -> SerialAMSenderC;
}
