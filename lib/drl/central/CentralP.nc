#include "Drl.h"
#include "DrlMessages.h"
#include "Exploration.h"

#if DRL_EXPLORATION != DRL_EPSILON_GREEDY
#error "central: its greedy action is not the argmax of a row of values, so it explores epsilon-greedily only (DRL_EXPLORATION)"
#endif

module CentralP @safe() {
  provides interface Init;
  provides interface Learner;
  uses {
    interface AMSend as ReportSend;
    interface Receive as ReportReceive;
    interface AMSend as JointSend;
    interface Receive as JointReceive;
    interface AMPacket;
    interface Timer<TMilli> as Wait;
    interface Traffic;
    interface ActionSelection as Exploration;
  }
}
implementation {
  enum { SINK = 0 };

  /* The sink's (allocated on every mote: one image for all). */
  int16_t q[CENTRAL_JOINT][CENTRAL_JOINT];
  uint8_t visits[CENTRAL_JOINT][CENTRAL_JOINT];
  uint8_t states[DRL_AGENTS];
  int32_t rewards[DRL_AGENTS];
  uint8_t reported;
  uint16_t jointState, jointAction;   /* of the iteration being learnt */

  uint8_t self;
  bool waiting;
  uint16_t iteration;
  uint16_t chosen, greedy;           /* joint actions to play / greedy */
  /* In an evaluation phase the sink decides greedy joint actions alone;
   * training's iteration number is kept aside. */
  bool evaluating;
  uint16_t evaluationGreedy, trainedIteration;
  message_t reportMsg, jointMsg;
  bool reportBusy, jointBusy;

  command error_t Init.init() {
    self = DRL_AGENT_OF_NODE(TOS_NODE_ID);
    return SUCCESS;
  }

  uint8_t digit(uint16_t joint, uint8_t agent) {
    while (agent--)
      joint /= DRL_ACTIONS;
    return (uint8_t)(joint % DRL_ACTIONS);
  }

  command uint8_t Learner.choose(uint8_t s) {
    if (evaluating) {
      iteration = trainedIteration;
      evaluating = FALSE;
    }
    return digit(chosen, self);
  }

  command uint8_t Learner.greedy(uint8_t s) {
    return digit(evaluating ? evaluationGreedy : greedy, self);
  }

  /* argmax over a row of joint actions, ties to the lowest joint index. */
  uint16_t argmax(const int16_t* row) {
    uint16_t a, b = 0;
    for (a = 1; a < CENTRAL_JOINT; a++)
      if (row[a] > row[b])
        b = a;
    return b;
  }

  void announce(uint16_t play, uint16_t best);
  void report(uint8_t s, int32_t r);

  /* The sink, with every report in (or given up on). */
  void learnAndDecide() {
    uint16_t next = 0;
    int32_t total = 0;
    int16_t* v;
    uint8_t i;
    call Wait.stop();
    call Traffic.missed(DRL_KIND_REPORT, drl_bits(DRL_ALL_AGENTS & ~(1 << SINK) & ~reported));
    for (i = DRL_AGENTS; i-- > 0;) {
      next = next * DRL_ACTIONS + states[i];
      total += rewards[i];
    }
    if (evaluating) {
      evaluationGreedy = argmax(q[next]);
      announce(evaluationGreedy, evaluationGreedy);
      return;
    }
    v = &q[jointState][jointAction];
    *v = fix_q_update(*v, fix_from_int(total, CENTRAL_Q_FRAC), q[next][argmax(q[next])], DRL_GAMMA16,
                      drl_visit_shift(&visits[jointState][jointAction]));
    greedy = argmax(q[next]);
    chosen = call Exploration.explore(greedy, CENTRAL_JOINT);
    call Exploration.step();
    jointState = next;
    jointAction = chosen;
    announce(chosen, greedy);
  }

  /* The joint actions of the next iteration, to every mote. */
  void announce(uint16_t play, uint16_t best) {
    drl_joint_msg_t* m;
    reported = 0;
    waiting = FALSE;
    if (!jointBusy && (m = call JointSend.getPayload(&jointMsg, sizeof(drl_joint_msg_t))) != NULL) {
      m->iteration = (uint16_t)(iteration + 1);
      m->chosen = play;
      m->greedy = best;
      if (call JointSend.send(AM_BROADCAST_ADDR, &jointMsg, sizeof(drl_joint_msg_t)) == SUCCESS)
        jointBusy = TRUE;
      else
        call Traffic.failed(DRL_KIND_JOINT);
    } else {
      call Traffic.failed(DRL_KIND_JOINT);
    }
    signal Learner.learnt(SUCCESS);
  }

  command error_t Learner.learn(uint32_t it, uint8_t s, int32_t r) {
    if (waiting)
      return EBUSY;
    iteration = (uint16_t)it;
    report(s, r);
    return SUCCESS;
  }

  /* No reward to learn from: the sink only decides the greedy joint action. */
  command error_t Learner.evaluate(uint32_t trained, uint8_t step, uint8_t s) {
    if (waiting)
      return EBUSY;
    if (!evaluating) {
      trainedIteration = iteration;
      evaluationGreedy = greedy;
      evaluating = TRUE;
    }
    iteration = drl_evaluation_tag(trained, step);
    report(s, 0);
    return SUCCESS;
  }

  /* This mote's state and reward, to the sink (the sink's own, kept). */
  void report(uint8_t s, int32_t r) {
    drl_report_msg_t* m;
    waiting = TRUE;
    if (self == SINK) {
      states[SINK] = s;
      rewards[SINK] = r;
      if ((reported | 1) == DRL_ALL_AGENTS)
        learnAndDecide();
      else
        call Wait.startOneShot(DRL_CENTRAL_WAIT_MS);
      return;
    }
    if (!reportBusy && (m = call ReportSend.getPayload(&reportMsg, sizeof(drl_report_msg_t))) != NULL) {
      m->iteration = iteration;
      m->state = s;
      m->reward = r;
      if (call ReportSend.send(DRL_NODE_OF_AGENT(SINK), &reportMsg, sizeof(drl_report_msg_t)) == SUCCESS)
        reportBusy = TRUE;
      else
        call Traffic.failed(DRL_KIND_REPORT);
    } else {
      call Traffic.failed(DRL_KIND_REPORT);
    }
    call Wait.startOneShot(2 * DRL_CENTRAL_WAIT_MS);
  }

  event void Wait.fired() {
    if (!waiting)
      return;
    if (self == SINK) {
      learnAndDecide();
    } else {
      /* No joint action: play the last one again. */
      call Traffic.missed(DRL_KIND_JOINT, 1);
      waiting = FALSE;
      signal Learner.learnt(SUCCESS);
    }
  }

  /* Besides iteration + 1, the number that may follow the open one: training's
   * after an evaluation phase, an evaluation phase's first after training. */
  uint16_t after() {
    return evaluating ? (uint16_t)(trainedIteration + 1) : drl_evaluation_tag((uint16_t)(iteration + 1), 1);
  }

  event message_t* ReportReceive.receive(message_t* msg, void* payload, uint8_t len) {
    drl_report_msg_t* p = payload;
    am_addr_t src = call AMPacket.source(msg);
    uint8_t j;
    call Traffic.received(DRL_KIND_REPORT, len);
    if (self != SINK || len != sizeof(drl_report_msg_t) || !DRL_NODE_IS_AGENT(src))
      return msg;
    j = DRL_AGENT_OF_NODE(src);
    /* A report for this iteration, or for the one about to start at the sink
     * (a training or an evaluation one). */
    if (p->iteration != iteration && !(!waiting && (p->iteration == (uint16_t)(iteration + 1) ||
                                                    p->iteration == after()))) {
      call Traffic.late(DRL_KIND_REPORT);
      return msg;
    }
    if ((reported >> j) & 1) {
      call Traffic.duplicate(DRL_KIND_REPORT);
      return msg;
    }
    states[j] = p->state < DRL_STATES ? p->state : 0;
    rewards[j] = p->reward;
    reported |= 1 << j;
    if (waiting && (reported | 1) == DRL_ALL_AGENTS)
      learnAndDecide();
    return msg;
  }

  event message_t* JointReceive.receive(message_t* msg, void* payload, uint8_t len) {
    drl_joint_msg_t* p = payload;
    call Traffic.received(DRL_KIND_JOINT, len);
    if (self == SINK || len != sizeof(drl_joint_msg_t))
      return msg;
    if (!waiting || p->iteration != (uint16_t)(iteration + 1)) {
      call Traffic.late(DRL_KIND_JOINT);
      return msg;
    }
    if (evaluating) {
      evaluationGreedy = p->greedy < CENTRAL_JOINT ? p->greedy : 0;
    } else {
      chosen = p->chosen < CENTRAL_JOINT ? p->chosen : 0;
      greedy = p->greedy < CENTRAL_JOINT ? p->greedy : 0;
    }
    call Wait.stop();
    waiting = FALSE;
    signal Learner.learnt(SUCCESS);
    return msg;
  }

  event void ReportSend.sendDone(message_t* m, error_t err) {
    reportBusy = FALSE;
    if (err == SUCCESS)
      call Traffic.sent(DRL_KIND_REPORT, sizeof(drl_report_msg_t));
    else
      call Traffic.failed(DRL_KIND_REPORT);
  }

  event void JointSend.sendDone(message_t* m, error_t err) {
    jointBusy = FALSE;
    if (err == SUCCESS)
      call Traffic.sent(DRL_KIND_JOINT, sizeof(drl_joint_msg_t));
    else
      call Traffic.failed(DRL_KIND_JOINT);
  }
}
