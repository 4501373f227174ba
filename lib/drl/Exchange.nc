/* One number per mote and iteration, broadcast and gathered: a mote shares
 * its own and collects those of the motes it expects (a bitmask by agent
 * index), until all have come or the timeout passes. done() lists what came;
 * a missing mote's entry in `values` is the last value heard from it (0 if
 * none yet), and the learner decides what to do with that. */
interface Exchange {
  command error_t share(uint16_t iteration, int32_t value, uint8_t expect, uint16_t timeoutMs);
  event void done(uint16_t iteration, const int32_t* values, uint8_t received);
}
