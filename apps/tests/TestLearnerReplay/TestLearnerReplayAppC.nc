#include "TestLearnerReplay.h"

/* The learner chosen by DRL=..., alone, fed REPLAY_ITERATIONS states and
 * rewards from a fixed generator instead of a room. */
configuration TestLearnerReplayAppC { }
implementation {
  components MainC, ReplayP, LearnerC, RandomC, SerialActiveMessageC, LedsC;
  components new SerialAMSenderC(AM_REPLAY_DONE) as DoneSender;

  ReplayP.Boot -> MainC;
  ReplayP.Learner -> LearnerC;
  ReplayP.SeedInit -> RandomC;
  ReplayP.SerialControl -> SerialActiveMessageC;
  ReplayP.DoneSend -> DoneSender;
  ReplayP.Leds -> LedsC;
}
