#include "RadioCounter.h"

configuration RadioCounterAppC { }
implementation {
  components MainC, RadioCounterC as App, LedsC;
  components new TimerMilliC() as CountTimer, new TimerMilliC() as ReportTimer;
  components ActiveMessageC, new AMSenderC(AM_RADIO_COUNT_MSG), new AMReceiverC(AM_RADIO_COUNT_MSG);
  components SerialActiveMessageC, new SerialAMSenderC(AM_RADIO_COUNT_REPORT);

  App.Boot -> MainC;
  App.Leds -> LedsC;
  App.CountTimer -> CountTimer;
  App.ReportTimer -> ReportTimer;

  App.RadioControl -> ActiveMessageC;
  App.RadioSend -> AMSenderC;
  App.RadioReceive -> AMReceiverC;
  App.RadioAMPacket -> AMReceiverC;
  App.RadioAcks -> AMSenderC;

  App.SerialControl -> SerialActiveMessageC;
  App.ReportSend -> SerialAMSenderC;
}
