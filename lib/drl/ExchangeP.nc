#include "Drl.h"
#include "DrlMessages.h"

generic module ExchangeP(uint8_t KIND) @safe() {
  provides interface Exchange;
  uses {
    interface AMSend;
    interface AMPacket;
    interface Receive;
    interface Timer<TMilli> as Deadline;
    interface Traffic;
  }
}
implementation {
  message_t msg;
  bool sending;
  bool started;               /* an iteration has been opened before */
  bool open;
  uint16_t iteration;
  uint8_t expect, received;   /* expect stays set between iterations */
  int32_t values[DRL_AGENTS];
  /* What came for the iteration after the open (or last closed) one before
   * this mote opened it; before its first iteration, for whichever iteration
   * the first message names. Anything else is late. */
  bool early;
  uint16_t earlyIteration;
  uint8_t earlyMask;
  int32_t earlyValues[DRL_AGENTS];

  void close() {
    call Deadline.stop();
    call Traffic.missed(KIND, drl_bits(expect & ~received));
    open = FALSE;
    signal Exchange.done(iteration, values, received);
  }

  task void complete() {
    if (open)
      close();
  }

  command error_t Exchange.share(uint16_t it, int32_t value, uint8_t expectMask, uint16_t timeoutMs) {
    drl_scalar_msg_t* m;
    uint8_t i;
    if (open)
      return EBUSY;
    open = TRUE;
    started = TRUE;
    iteration = it;
    expect = expectMask;
    received = 0;
    if (early && earlyIteration == it) {
      for (i = 0; i < DRL_AGENTS; i++)
        if ((earlyMask >> i) & 1)
          values[i] = earlyValues[i];
      received = earlyMask & expect;
    }
    early = FALSE;
    earlyMask = 0;
    m = call AMSend.getPayload(&msg, sizeof(drl_scalar_msg_t));
    if (m != NULL && !sending) {
      m->iteration = it;
      m->value = value;
      if (call AMSend.send(AM_BROADCAST_ADDR, &msg, sizeof(drl_scalar_msg_t)) == SUCCESS)
        sending = TRUE;
      else
        call Traffic.failed(KIND);
    } else {
      call Traffic.failed(KIND);
    }
    if ((received & expect) == expect)
      post complete();
    else
      call Deadline.startOneShot(timeoutMs);
    return SUCCESS;
  }

  event void AMSend.sendDone(message_t* m, error_t err) {
    sending = FALSE;
    if (err == SUCCESS)
      call Traffic.sent(KIND, sizeof(drl_scalar_msg_t));
    else
      call Traffic.failed(KIND);
  }

  event message_t* Receive.receive(message_t* m, void* payload, uint8_t len) {
    drl_scalar_msg_t* p = payload;
    am_addr_t src = call AMPacket.source(m);
    uint8_t agent, bit;
    uint16_t it;
    call Traffic.received(KIND, len);
    if (len != sizeof(drl_scalar_msg_t) || !DRL_NODE_IS_AGENT(src))
      return m;
    agent = DRL_AGENT_OF_NODE(src);
    bit = 1 << agent;
    if (started && !(expect & bit))
      return m;       /* overheard from a mote this one does not listen to */
    it = p->iteration;
    if (open && it == iteration) {
      if (received & bit) {
        call Traffic.duplicate(KIND);
        return m;
      }
      values[agent] = p->value;
      received |= bit;
      if ((received & expect) == expect)
        post complete();
    } else if (started ? it == (uint16_t)(iteration + 1) : (!early || it == earlyIteration)) {
      if (!early) {
        early = TRUE;
        earlyIteration = it;
        earlyMask = 0;
      }
      if (earlyMask & bit) {
        call Traffic.duplicate(KIND);
        return m;
      }
      earlyValues[agent] = p->value;
      earlyMask |= bit;
    } else if (started) {
      call Traffic.late(KIND);
    }
    return m;
  }

  event void Deadline.fired() {
    if (open)
      close();
  }
}
