/* The simulator's answer is its own energy ledger for the mote. */
configuration ActivityTimeC {
  provides interface ActivityTime;
}
implementation {
  components SimActivityTimeP;
  ActivityTime = SimActivityTimeP;
}
