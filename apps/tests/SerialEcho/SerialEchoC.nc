module SerialEchoC @safe() {
  uses {
    interface Boot;
    interface SplitControl as SerialControl;
    interface AMSend as Send;
    interface AMPacket;
    interface ActiveMessageAddress;
    interface Receive;
  }
}
implementation {
  message_t echo;
  bool busy;
  uint16_t received;
  uint16_t echoed;

  event void Boot.booted() {
    call AMPacket.setSource(&echo, call ActiveMessageAddress.amAddress());
    call AMPacket.setGroup(&echo, call ActiveMessageAddress.amGroup());
    call SerialControl.start();
  }
  event void SerialControl.startDone(error_t err) { }
  event void SerialControl.stopDone(error_t err) { }

  event message_t* Receive.receive(message_t* msg, void* payload, uint8_t len) {
    received++;
    if (!busy) {
      memcpy(call Send.getPayload(&echo, len), payload, len);
      if (call Send.send(AM_BROADCAST_ADDR, &echo, len) == SUCCESS)
        busy = TRUE;
    }
    return msg;
  }

  event void Send.sendDone(message_t* msg, error_t err) {
    busy = FALSE;
    if (err == SUCCESS)
      echoed++;
  }

  async event void ActiveMessageAddress.changed() { }
}
