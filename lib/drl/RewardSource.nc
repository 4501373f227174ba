/* Where a learner's reward comes from: its own local reward, the global
 * reward rebuilt from everyone's, or a weighted sum over its neighbourhood.
 * The reward comes back in 1/256 units of the setting's reward, so that
 * weighted sums keep their fractions. */
interface RewardSource {
  command error_t collect(uint16_t iteration, int32_t local);
  event void collected(int32_t reward256);
}
