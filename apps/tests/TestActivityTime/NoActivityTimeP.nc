/* ActivityTime that measures nothing (every value 0), for building this
 * application without the meter (-DACTIVITY_NO_METER): the difference in
 * ROM, RAM and CPU cycles is what ActivityTimeC costs. */
module NoActivityTimeP @safe() {
  provides interface ActivityTime;
}
implementation {
  async command uint32_t ActivityTime.cpuActiveMs() { return 0; }
  async command uint32_t ActivityTime.radioTxMs() { return 0; }
  async command uint32_t ActivityTime.radioRxMs() { return 0; }
}
