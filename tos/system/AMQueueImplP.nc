/* Serialises many senders onto one AMSend. Each client owns one slot, so a
 * client's second send before its sendDone is EBUSY; a send that was accepted
 * is always answered by exactly one sendDone, whatever happens below.
 * Like every module here, its idle state is all zeroes: the simulator ignores
 * initialisers of module variables. */
generic module AMQueueImplP(int numClients) @safe() {
  provides interface Send[uint8_t client];
  uses {
    interface AMSend[am_id_t id];
    interface AMPacket;
    interface Packet;
  }
}
implementation {
  message_t* queue[numClients];
  error_t failure[numClients];
  bool sending;            /* queue[current] is with the layer below */
  uint8_t current;
  uint8_t next_client;     /* where the round-robin search starts */

  task void failTask();

  /* Picks the next waiting client after the current one and sends its packet;
   * a refusal from below is reported to that client by failTask. */
  void trySend() {
    uint8_t i;
    if (sending)
      return;
    for (i = 0; i < numClients; i++) {
      uint8_t c = (next_client + i) % numClients;
      if (queue[c] != NULL && failure[c] == SUCCESS) {
        message_t* msg = queue[c];
        error_t err;
        current = c;
        sending = TRUE;
        next_client = (c + 1) % numClients;
        err = call AMSend.send[call AMPacket.type(msg)](call AMPacket.destination(msg),
                                                       msg, call Packet.payloadLength(msg));
        if (err != SUCCESS) {
          sending = FALSE;
          failure[c] = err;
          post failTask();
        }
        return;
      }
    }
  }

  task void failTask() {
    uint8_t c;
    for (c = 0; c < numClients; c++) {
      if (queue[c] != NULL && failure[c] != SUCCESS) {
        message_t* msg = queue[c];
        error_t err = failure[c];
        queue[c] = NULL;
        failure[c] = SUCCESS;
        signal Send.sendDone[c](msg, err);
      }
    }
    trySend();
  }

  command error_t Send.send[uint8_t client](message_t* msg, uint8_t len) {
    if (client >= numClients)
      return FAIL;
    if (queue[client] != NULL)
      return EBUSY;
    if (len > call Packet.maxPayloadLength())
      return ESIZE;
    call Packet.setPayloadLength(msg, len);
    queue[client] = msg;
    failure[client] = SUCCESS;
    trySend();
    return SUCCESS;
  }

  command error_t Send.cancel[uint8_t client](message_t* msg) {
    if (client >= numClients || queue[client] != msg || msg == NULL)
      return FAIL;
    if (sending && current == client)
      return call AMSend.cancel[call AMPacket.type(msg)](msg);
    failure[client] = ECANCEL;
    post failTask();
    return SUCCESS;
  }

  event void AMSend.sendDone[am_id_t id](message_t* msg, error_t err) {
    uint8_t c = current;
    if (!sending || queue[c] != msg)
      return;   /* not ours: another stack shares the AM layer */
    queue[c] = NULL;
    sending = FALSE;
    signal Send.sendDone[c](msg, err);
    trySend();
  }

  command uint8_t Send.maxPayloadLength[uint8_t client]() { return call Packet.maxPayloadLength(); }
  command void* Send.getPayload[uint8_t client](message_t* m, uint8_t len) {
    return call Packet.getPayload(m, len);
  }

  default event void Send.sendDone[uint8_t client](message_t* msg, error_t err) { }
}
