/* DRL=fmq: FMQ on the immediate reward. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components new FMQC(0) as FMQ;
  Learner = FMQ;
}
