/* An exploration policy: which action to take, with a schedule (epsilon,
 * temperature) that moves on once per iteration.
 *
 * select() weighs the current state's values itself. explore() serves the
 * learners whose greedy action is not the argmax of one row of values (a
 * policy table, variable elimination, a mixed strategy, a joint action): it
 * returns either `greedy` or an exploratory action of the n, so that every
 * learner's exploration goes through one component and one schedule. */
interface ActionSelection {
  command uint8_t select(const int16_t* values, uint8_t n);
  command uint16_t explore(uint16_t greedy, uint16_t n);
  command void step();
}
