#include "DrlMessages.h"

/* An Exchange over AM type AM, counted as message kind KIND (Traffic). */
generic configuration ExchangeC(am_id_t AM, uint8_t KIND) {
  provides interface Exchange;
}
implementation {
  components new ExchangeP(KIND), TrafficC;
  components new AMSenderC(AM), new AMReceiverC(AM);
  components new TimerMilliC() as Deadline;

  Exchange = ExchangeP;
  ExchangeP.AMSend -> AMSenderC;
  ExchangeP.AMPacket -> AMSenderC;
  ExchangeP.Receive -> AMReceiverC;
  ExchangeP.Deadline -> Deadline;
  ExchangeP.Traffic -> TrafficC;
}
