interface UartByte {
  async command error_t send(uint8_t byte);
  async command error_t receive(uint8_t* byte, uint8_t timeout);
}
