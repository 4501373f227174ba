/* What an authenticated radio refused since boot. */
interface AuthStats {
  /* Frames whose tag did not match (or too short to carry one), or from a
   * sender beyond AUTH_MAX_NODES. */
  command uint32_t forged();
  /* Frames with a good tag and a counter not above the sender's last. */
  command uint32_t replayed();
}
