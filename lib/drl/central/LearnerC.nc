#include "Drl.h"
#include "DrlMessages.h"

/* DRL=central. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components CentralP, RandomC, MainC, TrafficC;
  components new AMSenderC(AM_DRL_REPORT) as ReportSender, new AMReceiverC(AM_DRL_REPORT) as ReportReceiver;
  components new AMSenderC(AM_DRL_JOINT) as JointSender, new AMReceiverC(AM_DRL_JOINT) as JointReceiver;
  components new TimerMilliC() as Wait;

  Learner = CentralP;
  CentralP.ReportSend -> ReportSender;
  CentralP.ReportReceive -> ReportReceiver;
  CentralP.JointSend -> JointSender;
  CentralP.JointReceive -> JointReceiver;
  CentralP.AMPacket -> ReportSender;
  CentralP.Wait -> Wait;
  CentralP.Traffic -> TrafficC;
  CentralP.Random -> RandomC;
  MainC.SoftwareInit -> CentralP;
}
