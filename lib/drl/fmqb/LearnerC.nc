/* DRL=fmqb: FMQ on the bootstrapped target. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components new FMQC(1) as FMQ;
  Learner = FMQ;
}
