/* An exploration policy: which action to take given the values of the
 * current state's actions, with a schedule (epsilon, temperature) that moves
 * on once per iteration. */
interface ActionSelection {
  command uint8_t select(const int16_t* values, uint8_t n);
  command void step();
}
