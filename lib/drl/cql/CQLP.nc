#include "Drl.h"
#include "DrlMessages.h"
#include "Exploration.h"
#include "VariableElimination.h"

#if DRL_EXPLORATION != DRL_EPSILON_GREEDY
#error "cql: its greedy action is not the argmax of a row of values, so it explores epsilon-greedily only (DRL_EXPLORATION)"
#endif

/* A VE_UP message carries a whole table: it must fit one packet (less the
 * authentication trailer when the radio carries one: tos/lib/auth). */
#ifdef AM_AUTH
#include "Auth.h"
#define CQL_PAYLOAD_MAX (TOSH_DATA_LENGTH - AUTH_TRAILER_BYTES)
#else
#define CQL_PAYLOAD_MAX TOSH_DATA_LENGTH
#endif
#if 3 + 2 * DRL_VE_MAX_TABLE > CQL_PAYLOAD_MAX
#error "cql: this setting's variable-elimination tables do not fit a packet's payload; raise TOSH_DATA_LENGTH"
#endif

module CQLP @safe() {
  provides interface Init;
  provides interface Learner;
  provides interface Snapshot;
  uses {
    interface AMSend as UpSend;
    interface Receive as UpReceive;
    interface AMSend as DownSend;
    interface Receive as DownReceive;
    interface AMPacket;
    interface Exchange as Deltas;
    interface Timer<TMilli> as Wait;
    interface Traffic;
    interface ActionSelection as Exploration;
  }
}
implementation {
  enum { IDLE, WAIT_UP, WAIT_DOWN, WAIT_DELTA };

  /* This mote's terms: u(s_i, a_i) and, per owned edge, p(s_i, a_i, a_other). */
  int16_t unary[DRL_STATES][DRL_ACTIONS];
  int16_t pair[DRL_STATES][CQL_MAX_OWNED][DRL_ACTIONS][DRL_ACTIONS];
  uint8_t other[CQL_MAX_OWNED];
  uint8_t owned;
  uint8_t self, scope, recipient, senders, position;
  bool needed;                 /* some other mote's scope holds this one */

  uint8_t phase;
  uint16_t iteration;
  uint8_t state, nextState, action;
  int16_t reward;
  int32_t ownDelta;            /* this mote's part of the TD error */
  uint8_t best[DRL_AGENTS];    /* the greedy joint action; stale entries stay */
  /* An evaluation phase agrees on greedy joint actions with the same
   * elimination, for the phase's states; training's are kept aside. */
  bool evaluating;
  uint8_t trainedBest[DRL_AGENTS];
  uint16_t trainedIteration;
  uint8_t chosen[DRL_AGENTS];  /* the actions played this iteration */
  ve_msg_t in[DRL_AGENTS];    /* by sender, compacted when used */
  uint8_t inMask, downMask;
  uint8_t upLen;
  ve_msg_t out;
  uint8_t br[DRL_VE_MAX_TABLE];
  message_t upMsg, downMsg;
  bool upBusy, downBusy;

  command error_t Init.init() {
    const uint8_t scopes[DRL_AGENTS] = DRL_VE_SCOPE;
    const uint8_t recipients[DRL_AGENTS] = DRL_VE_RECIPIENT;
    const uint8_t allSenders[DRL_AGENTS] = DRL_VE_SENDERS;
    const uint8_t edges[DRL_AGENTS] = DRL_VE_OWNED_EDGES;
    const uint8_t positions[DRL_AGENTS] = DRL_VE_POSITION;
    uint8_t j;
    self = DRL_AGENT_OF_NODE(TOS_NODE_ID);
    if (self >= DRL_AGENTS)
      return SUCCESS;
    scope = scopes[self];
    recipient = recipients[self];
    senders = allSenders[self];
    position = positions[self];
    owned = 0;
    for (j = 0; j < DRL_AGENTS; j++)
      if ((edges[self] >> j) & 1)
        other[owned++] = j;
    needed = FALSE;
    for (j = 0; j < DRL_AGENTS; j++)
      if (j != self && ((scopes[j] >> self) & 1))
        needed = TRUE;
    return SUCCESS;
  }

  /* This mote's terms at state s for its action a and the others' in `joint`. */
  int32_t part(uint8_t s, uint8_t a, const uint8_t* joint) {
    int32_t sum = unary[s][a];
    uint8_t k;
    for (k = 0; k < owned; k++)
      sum += pair[s][k][a][joint[other[k]]];
    return sum;
  }

  command uint8_t Learner.choose(uint8_t s) {
    if (evaluating) {
      memcpy(best, trainedBest, sizeof best);
      iteration = trainedIteration;
      evaluating = FALSE;
    }
    state = s;
    action = (uint8_t)call Exploration.explore(best[self], DRL_ACTIONS);
    chosen[self] = action;
    return action;
  }

  command uint8_t Learner.greedy(uint8_t s) {
    return best[self];
  }

  void shareDelta() {
    ownDelta = (int32_t)reward + fix_mul_q16(part(nextState, best[self], best), DRL_GAMMA16)
               - part(state, action, chosen);
    phase = WAIT_DELTA;
    if (call Deltas.share(iteration, ownDelta, DRL_ALL_AGENTS & ~(1 << self), DRL_AGENTS * DRL_CQL_HOP_MS) != SUCCESS) {
      phase = IDLE;
      signal Learner.learnt(FAIL);
    }
  }

  /* Back-substitution, once the motes of the scope have fixed their actions. */
  void decide() {
    drl_ve_down_msg_t* m;
    call Wait.stop();
    call Traffic.missed(DRL_KIND_VE_DOWN, drl_bits(scope & ~downMask));
    best[self] = ve_best_response(scope, br, best);
    if (needed && !downBusy && (m = call DownSend.getPayload(&downMsg, sizeof(drl_ve_down_msg_t))) != NULL) {
      m->iteration = iteration;
      m->best = best[self];
      m->chosen = action;
      if (call DownSend.send(AM_BROADCAST_ADDR, &downMsg, sizeof(drl_ve_down_msg_t)) == SUCCESS)
        downBusy = TRUE;
      else
        call Traffic.failed(DRL_KIND_VE_DOWN);
    } else if (needed) {
      call Traffic.failed(DRL_KIND_VE_DOWN);
    }
    if (evaluating) {
      phase = IDLE;
      inMask = 0;
      downMask = 0;
      signal Learner.learnt(SUCCESS);
    } else {
      shareDelta();
    }
  }

  void waitForScope() {
    phase = WAIT_DOWN;
    if ((downMask & scope) == scope)
      decide();
    else
      call Wait.startOneShot(2 * (DRL_AGENTS - position) * DRL_CQL_HOP_MS);
  }

  /* This mote's elimination, with the tables that have come. */
  void eliminate() {
    drl_ve_up_msg_t* m;
    uint8_t n = 0, j;
    uint16_t k, size;
    call Wait.stop();
    call Traffic.missed(DRL_KIND_VE_UP, drl_bits(senders & ~inMask));
    for (j = 0; j < DRL_AGENTS; j++)
      if ((inMask >> j) & 1)
        in[n++] = in[j];
    ve_eliminate(self, scope, unary[nextState], (const int16_t(*)[VE_ACTIONS][VE_ACTIONS])pair[nextState],
                 other, owned, in, n, &out, br);
    if (recipient == VE_NO_AGENT) {
      waitForScope();     /* a root: scope is empty, so it decides at once */
      return;
    }
    size = ve_table_size(scope);
    m = call UpSend.getPayload(&upMsg, sizeof(drl_ve_up_msg_t));
    if (m != NULL && !upBusy) {
      m->iteration = iteration;
      m->scope = scope;
      for (k = 0; k < size; k++)
        m->table[k] = out.table[k];
      upLen = (uint8_t)(offsetof(drl_ve_up_msg_t, table) + 2 * size);
      if (call UpSend.send(DRL_NODE_OF_AGENT(recipient), &upMsg, upLen) == SUCCESS)
        upBusy = TRUE;
      else
        call Traffic.failed(DRL_KIND_VE_UP);
    } else {
      call Traffic.failed(DRL_KIND_VE_UP);
    }
    waitForScope();
  }

  void eliminateWhenReady() {
    phase = WAIT_UP;
    if ((inMask & senders) == senders)
      eliminate();
    else
      call Wait.startOneShot((position + 1) * DRL_CQL_HOP_MS);
  }

  command error_t Learner.learn(uint32_t it, uint8_t s, int32_t r) {
    if (phase != IDLE)
      return EBUSY;
    iteration = (uint16_t)it;
    nextState = s;
    reward = fix_from_int(r, CQL_Q_FRAC);
    eliminateWhenReady();
    return SUCCESS;
  }

  /* The elimination alone, for the greedy joint action in s. */
  command error_t Learner.evaluate(uint32_t trained, uint8_t step, uint8_t s) {
    if (phase != IDLE)
      return EBUSY;
    if (!evaluating) {
      memcpy(trainedBest, best, sizeof best);
      trainedIteration = iteration;
      evaluating = TRUE;
    }
    iteration = drl_evaluation_tag(trained, step);
    nextState = s;
    eliminateWhenReady();
    return SUCCESS;
  }

  event void Wait.fired() {
    if (phase == WAIT_UP)
      eliminate();
    else if (phase == WAIT_DOWN)
      decide();
  }

  /* Tables and actions are kept for the iteration they name: one that comes
   * for the iteration about to start (a sender a little ahead) is kept too. */
  bool current(uint16_t it) {
    return it == iteration && phase != IDLE;
  }

  bool nextOne(uint16_t it) {
    uint16_t after = evaluating ? (uint16_t)(trainedIteration + 1)
                                : drl_evaluation_tag((uint16_t)(iteration + 1), 1);
    return phase == IDLE && (it == (uint16_t)(iteration + 1) || it == after);
  }

  event message_t* UpReceive.receive(message_t* msg, void* payload, uint8_t len) {
    drl_ve_up_msg_t* p = payload;
    am_addr_t src = call AMPacket.source(msg);
    uint8_t j, bit;
    uint16_t k, size;
    call Traffic.received(DRL_KIND_VE_UP, len);
    if (!DRL_NODE_IS_AGENT(src) || len < offsetof(drl_ve_up_msg_t, table))
      return msg;
    j = DRL_AGENT_OF_NODE(src);
    bit = 1 << j;
    if (!(senders & bit))
      return msg;
    if (!(current(p->iteration) && phase == WAIT_UP) && !nextOne(p->iteration)) {
      call Traffic.late(DRL_KIND_VE_UP);
      return msg;
    }
    if (inMask & bit) {
      call Traffic.duplicate(DRL_KIND_VE_UP);
      return msg;
    }
    size = ve_table_size(p->scope);
    if (size > DRL_VE_MAX_TABLE || len != offsetof(drl_ve_up_msg_t, table) + 2 * size)
      return msg;
    in[j].scope = p->scope;
    for (k = 0; k < size; k++)
      in[j].table[k] = p->table[k];
    inMask |= bit;
    if (phase == WAIT_UP && (inMask & senders) == senders)
      eliminate();
    return msg;
  }

  event message_t* DownReceive.receive(message_t* msg, void* payload, uint8_t len) {
    drl_ve_down_msg_t* p = payload;
    am_addr_t src = call AMPacket.source(msg);
    uint8_t j, bit;
    call Traffic.received(DRL_KIND_VE_DOWN, len);
    if (!DRL_NODE_IS_AGENT(src) || len != sizeof(drl_ve_down_msg_t))
      return msg;
    j = DRL_AGENT_OF_NODE(src);
    bit = 1 << j;
    if (!(scope & bit))
      return msg;       /* not an action this mote's terms depend on */
    if (!current(p->iteration) || phase == WAIT_DELTA) {
      call Traffic.late(DRL_KIND_VE_DOWN);
      return msg;
    }
    if (downMask & bit) {
      call Traffic.duplicate(DRL_KIND_VE_DOWN);
      return msg;
    }
    best[j] = p->best < DRL_ACTIONS ? p->best : 0;
    if (!evaluating)       /* the actions of an evaluation are nobody's to learn from */
      chosen[j] = p->chosen < DRL_ACTIONS ? p->chosen : 0;
    downMask |= bit;
    if (phase == WAIT_DOWN && (downMask & scope) == scope)
      decide();
    return msg;
  }

  event void UpSend.sendDone(message_t* m, error_t err) {
    upBusy = FALSE;
    if (err == SUCCESS)
      call Traffic.sent(DRL_KIND_VE_UP, upLen);
    else
      call Traffic.failed(DRL_KIND_VE_UP);
  }

  event void DownSend.sendDone(message_t* m, error_t err) {
    downBusy = FALSE;
    if (err == SUCCESS)
      call Traffic.sent(DRL_KIND_VE_DOWN, sizeof(drl_ve_down_msg_t));
    else
      call Traffic.failed(DRL_KIND_VE_DOWN);
  }

  event void Deltas.done(uint16_t it, const int32_t* values, uint8_t received) {
    uint8_t j, k;
    uint8_t all = DRL_ALL_AGENTS & ~(1 << self);
    int32_t delta = ownDelta;
    int16_t step;
    phase = IDLE;
    inMask = 0;
    downMask = 0;
    if ((received & all) == all) {
      for (j = 0; j < DRL_AGENTS; j++)
        if (j != self)
          delta = fix_add32_sat(delta, values[j]);
      step = fix_sat16(fix_rshift_round(delta, DRL_CQL_ALPHA_SHIFT));
      unary[state][action] = fix_sat16((int32_t)unary[state][action] + step);
      for (k = 0; k < owned; k++) {
        int16_t* w = &pair[state][k][action][chosen[other[k]]];
        *w = fix_sat16((int32_t)*w + step);
      }
    }
    call Exploration.step();
    signal Learner.learnt(SUCCESS);
  }

  /* What a checkpoint keeps: the learnt variables. */
  command void* Snapshot.region(uint8_t part, uint16_t* size) {
    switch (part) {
    case 0: *size = sizeof unary; return unary;
    case 1: *size = sizeof pair; return pair;
    default: return NULL;
    }
  }
}
