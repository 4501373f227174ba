/* Stamps destination and AM type, then hands the packet to its queue slot. */
generic module AMQueueEntryP(am_id_t amId) @safe() {
  provides interface AMSend;
  uses {
    interface Send;
    interface AMPacket;
  }
}
implementation {
  command error_t AMSend.send(am_addr_t dest, message_t* msg, uint8_t len) {
    call AMPacket.setDestination(msg, dest);
    call AMPacket.setType(msg, amId);
    return call Send.send(msg, len);
  }

  command error_t AMSend.cancel(message_t* msg) { return call Send.cancel(msg); }
  event void Send.sendDone(message_t* m, error_t err) { signal AMSend.sendDone(m, err); }
  command uint8_t AMSend.maxPayloadLength() { return call Send.maxPayloadLength(); }
  command void* AMSend.getPayload(message_t* m, uint8_t len) { return call Send.getPayload(m, len); }
}
