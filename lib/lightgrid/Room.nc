/* The room as a mote sees it: its lamp (the actuator) and what it senses
 * afterwards. In the simulator the room is the simulator's environment model
 * (tossim/platform/RoomC); on the testbed a room node plays it over the radio.
 * Either way an iteration is: act, then one observed() for that iteration. */
interface Room {
  /* Sets this mote's lamp for the current iteration. `greedy` is the
   * learner's greedy action in the current state: the room records the greedy
   * joint action for the convergence metric and never uses it otherwise. */
  command error_t act(uint8_t level, uint8_t greedy);

  /* The iteration's outcome: the light class now sensed at the mote's own cell
   * (0 dark, 1 lit once, 2 over-lit) and the mote's local reward, in the
   * setting's integer reward units. `last` marks the experiment's final
   * iteration. */
  event void observed(uint32_t iteration, uint8_t state, int32_t reward, bool last);
}
