#include "SerialCounter.h"

/* Sends serial_counter_msg 0, 1, 2, ... over the serial AM stack on a timer,
 * and shows the counter's low bits on the LEDs. The serial stack leaves a
 * frame's source and group as found (TinyOS 2.1.2), so the app writes its
 * own AM address and group into them. */
configuration SerialCounterAppC { }
implementation {
  components MainC, SerialCounterC as App, LedsC;
  components new TimerMilliC() as SendTimer;
  components SerialActiveMessageC, new SerialAMSenderC(AM_SERIAL_COUNTER_MSG);
  components ActiveMessageAddressC;

  App.Boot -> MainC;
  App.Leds -> LedsC;
  App.SendTimer -> SendTimer;
  App.SerialControl -> SerialActiveMessageC;
  App.AMSend -> SerialAMSenderC;
  App.AMPacket -> SerialAMSenderC;
  App.ActiveMessageAddress -> ActiveMessageAddressC;
}
