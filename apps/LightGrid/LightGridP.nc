#include "LightGrid.h"
#include "Drl.h"

/* The iteration period: the learner's own (DRL_PERIOD_MS) if it needs longer. */
#ifndef LIGHTGRID_PERIOD_MS
#ifdef DRL_PERIOD_MS
#define LIGHTGRID_PERIOD_MS DRL_PERIOD_MS
#else
#define LIGHTGRID_PERIOD_MS 250
#endif
#endif

/* One mote of the light grid. Every LIGHTGRID_PERIOD_MS: choose a level,
 * light the lamp (the LEDs show it), and hand the room's answer to the
 * learner. A node that is not a mote of the setting (node 0 is the room's)
 * stays idle. */
module LightGridP @safe() {
  uses {
    interface Boot;
    interface Timer<TMilli> as Iteration;
    interface Room;
    interface Learner;
    interface SplitControl as RadioControl;
    interface SplitControl as SerialControl;
    interface AMSend as StatusSend;
    interface AMSend as TrafficSend;
    interface TrafficLog;
    interface ActivityTime;
    interface Leds;
  }
}
implementation {
  uint32_t completed;
  int32_t rewardTotal;
  int32_t pendingReward;
  uint8_t state, nextState;
  uint8_t action, greedy;
  uint16_t overruns;
  uint16_t unchangedFor;      /* iterations the greedy action has stayed the same */
  bool waiting;               /* acted; the iteration's update is not done */
  bool last;                  /* the iteration in progress is the experiment's last */
  bool finished;

  message_t statusMsg, trafficMsg;
  bool reporting;
  bool reportPending;         /* a report fell due while the last one was going out */
  uint8_t trafficKind;        /* the next kind to report */
  uint32_t reportIteration;

  void iterationDone();
  void finish();
  void sendStatus();
  void sendTraffic();

  bool member() {
    return TOS_NODE_ID >= 1 && TOS_NODE_ID <= DRL_AGENTS;
  }

  event void Boot.booted() {
    if (!member())
      return;
    call SerialControl.start();
    call RadioControl.start();
  }

  event void RadioControl.startDone(error_t err) {
    if (err != SUCCESS)
      call RadioControl.start();
    else if (!finished)
      call Iteration.startPeriodic(LIGHTGRID_PERIOD_MS);
  }

  event void SerialControl.startDone(error_t err) {
    if (err != SUCCESS)
      call SerialControl.start();
  }

  event void RadioControl.stopDone(error_t err) {
    if (finished)
      sendStatus();
  }
  event void SerialControl.stopDone(error_t err) { }

  void showLevel(uint8_t level) {
    call Leds.set(level == 0 ? 0 : level == 1 ? LEDS_LED0 : LEDS_LED0 | LEDS_LED1);
  }

  /* The experiment is over: the radio goes off first, so that the final
   * report's radio time and message counts are the whole of it; a frame
   * still going out is waited for. */
  void finish() {
    error_t err = call RadioControl.stop();
    if (err == EBUSY)
      call Iteration.startOneShot(LIGHTGRID_STOP_RETRY_MS);
    else if (err != SUCCESS)
      sendStatus();
  }

  event void Iteration.fired() {
    uint8_t g;
    if (finished) {
      finish();
      return;
    }
    if (waiting) {
      if (overruns < 0xffff)
        overruns++;
      return;
    }
    action = call Learner.choose(state);
    g = call Learner.greedy(state);
    if (g == greedy) {
      if (unchangedFor < 0xffff)
        unchangedFor++;
    } else {
      greedy = g;
      unchangedFor = 0;
    }
    if (call Room.act(action, greedy) == SUCCESS) {
      waiting = TRUE;
      showLevel(action);
    }
  }

  event void Room.observed(uint32_t iteration, uint8_t s, int32_t reward, bool isLast) {
    nextState = s;
    pendingReward = reward;
    last = isLast;
    if (call Learner.learn(iteration, s, reward) != SUCCESS)
      iterationDone();
  }

  event void Learner.learnt(error_t result) {
    iterationDone();
  }

  void iterationDone() {
    int32_t sum = rewardTotal + pendingReward;
    /* Saturate: the sum of int32 rewards is kept as an int32. */
    if (pendingReward > 0 && sum < rewardTotal)
      sum = INT32_MAX;
    else if (pendingReward < 0 && sum > rewardTotal)
      sum = INT32_MIN;
    rewardTotal = sum;
    state = nextState;
    completed++;
    waiting = FALSE;
    if (last) {
      finished = TRUE;
      call Iteration.stop();
      finish();
    } else if (completed % LIGHTGRID_REPORT_EVERY == 0) {
      sendStatus();
    }
  }

  /* ---- serial reports --------------------------------------------------- */

  void reportDone() {
    reporting = FALSE;
    if (reportPending) {
      reportPending = FALSE;
      sendStatus();
    }
  }

  void sendStatus() {
    lightgrid_status_t* m;
    if (reporting) {
      reportPending = TRUE;
      return;
    }
    m = call StatusSend.getPayload(&statusMsg, sizeof(lightgrid_status_t));
    if (m == NULL)
      return;
    reportIteration = completed;
    m->iteration = completed;
    m->reward_total = rewardTotal;
    m->cpu_ms = call ActivityTime.cpuActiveMs();
    m->radio_tx_ms = call ActivityTime.radioTxMs();
    m->radio_rx_ms = call ActivityTime.radioRxMs();
    m->overruns = overruns;
    m->state = state;
    m->action = action;
    m->greedy = call Learner.greedy(state);
    m->flags = (unchangedFor >= LIGHTGRID_SETTLED_AFTER ? LIGHTGRID_SETTLED : 0) |
               (finished ? LIGHTGRID_FINAL : 0);
    if (call StatusSend.send(AM_BROADCAST_ADDR, &statusMsg, sizeof(lightgrid_status_t)) == SUCCESS) {
      reporting = TRUE;
      trafficKind = 0;
    }
  }

  event void StatusSend.sendDone(message_t* msg, error_t err) {
    sendTraffic();
  }

  void sendTraffic() {
    lightgrid_traffic_t* m;
    drl_traffic_t t;
    if (trafficKind >= DRL_MESSAGE_KINDS) {
      reportDone();
      return;
    }
    m = call TrafficSend.getPayload(&trafficMsg, sizeof(lightgrid_traffic_t));
    call TrafficLog.read(trafficKind, &t);
    if (m == NULL) {
      reportDone();
      return;
    }
    m->iteration = reportIteration;
    m->kind = trafficKind;
    m->sent = t.sent;
    m->received = t.received;
    m->missed = t.missed;
    m->late = t.late;
    m->duplicate = t.duplicate;
    m->bytes_sent = t.bytesSent;
    m->bytes_received = t.bytesReceived;
    trafficKind++;
    if (call TrafficSend.send(AM_BROADCAST_ADDR, &trafficMsg, sizeof(lightgrid_traffic_t)) != SUCCESS)
      reportDone();
  }

  event void TrafficSend.sendDone(message_t* msg, error_t err) {
    sendTraffic();
  }
}
