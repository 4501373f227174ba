interface PacketAcknowledgements {
  async command error_t requestAck(message_t* msg);
  async command error_t noAck(message_t* msg);
  async command bool wasAcked(message_t* msg);
}
