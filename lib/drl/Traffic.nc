/* A learner's account of its own radio messages, by message kind (0 ..
 * DRL_MESSAGE_KINDS - 1, numbered by the learner): what it sent, what it
 * received (all of it), what it waited for and did not get in time, and what
 * it received too late to use or twice. */
interface Traffic {
  command void sent(uint8_t kind, uint8_t bytes);
  command void received(uint8_t kind, uint8_t bytes);
  command void missed(uint8_t kind, uint8_t count);
  command void late(uint8_t kind);
  command void duplicate(uint8_t kind);
}
