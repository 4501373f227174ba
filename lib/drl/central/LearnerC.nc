#include "Drl.h"
#include "DrlMessages.h"

/* DRL=central. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components CentralP, MainC, TrafficC;
  components new ExplorationC(CENTRAL_Q_FRAC) as Exploration;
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
  CentralP.Exploration -> Exploration;
  MainC.SoftwareInit -> CentralP;
}
