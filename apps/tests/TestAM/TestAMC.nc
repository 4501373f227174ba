module TestAMC @safe() {
  uses {
    interface Boot;
    interface SplitControl as RadioControl;
    interface Timer<TMilli>;
    interface AMSend as SendA;
    interface AMSend as SendB;
    interface PacketAcknowledgements as Acks;
    interface AMPacket;
    interface Receive as ReceiveA;
    interface Receive as ReceiveB;
    interface Receive as SnoopB;
  }
}
implementation {
  enum {
    ROUNDS = 20,
    CANCEL_QUEUED = 5,    /* this round's unicast is cancelled while queued */
    CANCEL_ON_RADIO = 6,  /* this round's broadcast is cancelled in backoff */
  };

  message_t msgA, msgB;
  message_t spare[2];
  message_t* nextFree;       /* the buffer handed down last time */

  /* Sender's results (mote 0). */
  error_t oversize;          /* ESIZE expected */
  error_t offSend;           /* SUCCESS: queued, then failed below */
  error_t offSendDone;       /* EOFF expected in that send's sendDone */
  uint16_t sendsAccepted;
  uint16_t sendDoneErrors;
  uint16_t busyRefusals;     /* EBUSY while a send was pending */
  uint16_t sendDones;
  uint16_t acked;
  uint16_t cancelled;        /* sendDones with ECANCEL */
  error_t cancelQueued;      /* SUCCESS expected */
  error_t cancelOnRadio;     /* SUCCESS expected */
  error_t cancelNothing;     /* FAIL expected: that buffer is not being sent */
  uint8_t rounds;

  /* Receivers' results. */
  uint16_t receivedA;        /* broadcasts on type 10 */
  uint16_t receivedB;        /* unicasts on type 11 addressed to this mote */
  uint16_t snoopedB;         /* unicasts on type 11 addressed to another mote */
  uint16_t swapChecked;
  uint16_t swapBroken;
  uint16_t lastSource;

  event void Boot.booted() {
    oversize = call SendA.send(AM_BROADCAST_ADDR, &msgA, TOSH_DATA_LENGTH + 1);
    /* Accepted, but the radio is off: its sendDone must come with EOFF. */
    offSend = call SendA.send(AM_BROADCAST_ADDR, &msgA, 1);
    call RadioControl.start();
  }

  event void RadioControl.startDone(error_t err) {
    if (TOS_NODE_ID == 0)
      call Timer.startPeriodic(100);
  }

  event void RadioControl.stopDone(error_t err) { }

  void trySend(bool isA, message_t* msg, am_addr_t dest) {
    error_t err;
    uint8_t* p = isA ? call SendA.getPayload(msg, 2) : call SendB.getPayload(msg, 2);
    p[0] = rounds;
    p[1] = isA;
    if (!isA)
      call Acks.requestAck(msg);
    err = isA ? call SendA.send(dest, msg, 2) : call SendB.send(dest, msg, 2);
    if (err == SUCCESS) {
      sendsAccepted++;
    } else if (err == EBUSY) {
      busyRefusals++;
    }
  }

  event void Timer.fired() {
    if (++rounds > ROUNDS) {
      call Timer.stop();
      return;
    }
    trySend(TRUE, &msgA, AM_BROADCAST_ADDR);
    if (rounds == CANCEL_ON_RADIO)
      cancelOnRadio = call SendA.cancel(&msgA);
    trySend(TRUE, &msgA, AM_BROADCAST_ADDR);      /* still pending: EBUSY */
    trySend(FALSE, &msgB, (rounds & 1) ? 1 : 2);  /* 1 hears its own, snoops 2's */
    if (rounds == CANCEL_QUEUED)
      cancelQueued = call SendB.cancel(&msgB);
    if (rounds == 1)
      cancelNothing = call SendB.cancel(&spare[0]);
  }

  void countDone(error_t err) {
    sendDones++;
    if (err == ECANCEL)
      cancelled++;
    else if (err != SUCCESS)
      sendDoneErrors++;
  }

  event void SendA.sendDone(message_t* msg, error_t err) {
    if (rounds == 0) {
      sendDones++;
      offSendDone = err;
    } else {
      countDone(err);
    }
  }

  event void SendB.sendDone(message_t* msg, error_t err) {
    countDone(err);
    if (err == SUCCESS && call Acks.wasAcked(msg))
      acked++;
  }

  /* Hands down a buffer other than the one just received, and checks that
   * the next packet arrives in the buffer handed down before. */
  message_t* swap(message_t* msg) {
    message_t* give;
    if (nextFree != NULL) {
      swapChecked++;
      if (msg != nextFree)
        swapBroken++;
    }
    give = (msg == &spare[0]) ? &spare[1] : &spare[0];
    nextFree = give;
    lastSource = call AMPacket.source(msg);
    return give;
  }

  event message_t* ReceiveA.receive(message_t* msg, void* payload, uint8_t len) {
    receivedA++;
    return swap(msg);
  }

  event message_t* ReceiveB.receive(message_t* msg, void* payload, uint8_t len) {
    receivedB++;
    return swap(msg);
  }

  event message_t* SnoopB.receive(message_t* msg, void* payload, uint8_t len) {
    snoopedB++;
    return swap(msg);
  }
}
