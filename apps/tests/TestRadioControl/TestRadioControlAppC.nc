#include "TestRadioControl.h"

configuration TestRadioControlAppC { }
implementation {
  components MainC, TestRadioControlC as App, ActiveMessageC;
  components SerialActiveMessageC, new SerialAMSenderC(AM_TEST_RADIO_RESULT), new TimerMilliC();

  App.Boot -> MainC;
  App.RadioControl -> ActiveMessageC;
  App.RadioSend -> ActiveMessageC.AMSend[AM_TEST_RADIO_FRAME];
  App.SerialControl -> SerialActiveMessageC;
  App.ReportSend -> SerialAMSenderC;
  App.ReportTimer -> TimerMilliC;
}
