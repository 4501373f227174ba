/* DRL=il: the learner this build uses. */
configuration LearnerC {
  provides interface Learner;
}
implementation {
  components ILC;
  Learner = ILC;
}
