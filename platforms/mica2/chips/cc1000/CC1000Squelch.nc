/* The receiver's noise floor, as an RSSI clear threshold: a reading above it
 * (weaker than the threshold's signal) is a clear channel. */
interface CC1000Squelch {
  /* Folds in one reading taken while the channel was thought idle. */
  command void adjust(uint16_t reading);
  async command uint16_t get();
  /* TRUE once enough readings have been folded in. */
  command bool settled();
}
