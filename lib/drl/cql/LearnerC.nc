#include "Drl.h"
#include "Checkpoint.h"
#include "DrlMessages.h"

/* DRL=cql. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components CQLP, MainC, TrafficC;
  components new AMSenderC(AM_DRL_VE_UP) as UpSender, new AMReceiverC(AM_DRL_VE_UP) as UpReceiver;
  components new AMSenderC(AM_DRL_VE_DOWN) as DownSender, new AMReceiverC(AM_DRL_VE_DOWN) as DownReceiver;
  components new ExchangeC(AM_DRL_DELTA, DRL_KIND_DELTA) as Deltas;
  components new TimerMilliC() as Wait;
  components new ExplorationC(CQL_Q_FRAC) as Exploration;

  Learner = CQLP;
  CQLP.UpSend -> UpSender;
  CQLP.UpReceive -> UpReceiver;
  CQLP.DownSend -> DownSender;
  CQLP.DownReceive -> DownReceiver;
  CQLP.AMPacket -> UpSender;
  CQLP.Deltas -> Deltas;
  CQLP.Wait -> Wait;
  CQLP.Traffic -> TrafficC;
  CQLP.Exploration -> Exploration;
  MainC.SoftwareInit -> CQLP;

  components CheckpointC;
  CheckpointC.Snapshot[unique(UQ_CHECKPOINT_SNAPSHOT)] -> CQLP;
}
