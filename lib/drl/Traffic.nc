/* A learner's account of its own radio messages, by message kind (0 ..
 * DRL_MESSAGE_KINDS - 1, numbered by the learner): what it sent, what it
 * received (all of it), what it waited for and did not get in time, what
 * it received too late to use or twice, and what it could not send. */
interface Traffic {
  command void sent(uint8_t kind, uint8_t bytes);
  command void received(uint8_t kind, uint8_t bytes);
  command void missed(uint8_t kind, uint8_t count);
  command void late(uint8_t kind);
  command void duplicate(uint8_t kind);
  /* A message the learner meant to send did not go out: its buffer was still
   * busy with the last one, the radio refused it, or reported it failed. */
  command void failed(uint8_t kind);
}
