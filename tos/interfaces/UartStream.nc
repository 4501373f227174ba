interface UartStream {
  async command error_t send(uint8_t* buf, uint16_t len);
  async event void sendDone(uint8_t* buf, uint16_t len, error_t error);
  async command error_t enableReceiveInterrupt();
  async command error_t disableReceiveInterrupt();
  async event void receivedByte(uint8_t byte);
  async command error_t receive(uint8_t* buf, uint16_t len);
  async event void receiveDone(uint8_t* buf, uint16_t len, error_t error);
}
