#include "RadioCounter.h"

module RadioCounterC @safe() {
  uses {
    interface Boot;
    interface Leds;
    interface Timer<TMilli> as CountTimer;
    interface Timer<TMilli> as ReportTimer;
    interface SplitControl as RadioControl;
    interface AMSend as RadioSend;
    interface Receive as RadioReceive;
    interface AMPacket as RadioAMPacket;
    interface PacketAcknowledgements as RadioAcks;
    interface SplitControl as SerialControl;
    interface AMSend as ReportSend;
  }
}
implementation {
  message_t countMsg;
  message_t reportMsg;
  bool countBusy;
  bool reportBusy;
  uint16_t counter;
  uint32_t sent;
  uint32_t sendFailed;
  uint32_t received;
  uint32_t acked;
  uint16_t lastCounter;
  uint16_t lastSource;

  event void Boot.booted() {
    call RadioControl.start();
    call SerialControl.start();
  }

  event void RadioControl.startDone(error_t err) {
    if (err == SUCCESS) {
      if (RADIO_COUNT_PERIOD_MS > 0)
        call CountTimer.startPeriodic(RADIO_COUNT_PERIOD_MS);
    } else
      call RadioControl.start();
  }

  event void RadioControl.stopDone(error_t err) { }

  event void SerialControl.startDone(error_t err) {
    if (err == SUCCESS)
      call ReportTimer.startPeriodic(RADIO_COUNT_REPORT_MS);
  }

  event void SerialControl.stopDone(error_t err) { }

  event void CountTimer.fired() {
    radio_count_msg_t* m;
    if (RADIO_COUNT_LIMIT && counter >= RADIO_COUNT_LIMIT) {
      call CountTimer.stop();
      return;
    }
    counter++;
    if (countBusy) {
      sendFailed++;
      return;
    }
    m = call RadioSend.getPayload(&countMsg, sizeof(radio_count_msg_t));
    m->counter = counter;
    if (RADIO_COUNT_DEST != AM_BROADCAST_ADDR)
      call RadioAcks.requestAck(&countMsg);
    if (call RadioSend.send(RADIO_COUNT_DEST, &countMsg, sizeof(radio_count_msg_t)) == SUCCESS)
      countBusy = TRUE;
    else
      sendFailed++;
  }

  event void RadioSend.sendDone(message_t* msg, error_t err) {
    countBusy = FALSE;
    if (err == SUCCESS) {
      sent++;
      if (RADIO_COUNT_DEST != AM_BROADCAST_ADDR && call RadioAcks.wasAcked(msg))
        acked++;
    } else
      sendFailed++;
  }

  event message_t* RadioReceive.receive(message_t* msg, void* payload, uint8_t len) {
    if (len == sizeof(radio_count_msg_t)) {
      radio_count_msg_t* m = payload;
      received++;
      lastCounter = m->counter;
      lastSource = call RadioAMPacket.source(msg);
      call Leds.set(lastCounter & 7);
    }
    return msg;
  }

  event void ReportTimer.fired() {
    radio_count_report_t* r;
    if (reportBusy)
      return;
    r = call ReportSend.getPayload(&reportMsg, sizeof(radio_count_report_t));
    r->node = TOS_NODE_ID;
    r->sent = sent;
    r->send_failed = sendFailed;
    r->received = received;
    r->last_counter = lastCounter;
    r->last_source = lastSource;
    r->acked = acked;
    if (call ReportSend.send(AM_BROADCAST_ADDR, &reportMsg, sizeof(radio_count_report_t)) == SUCCESS)
      reportBusy = TRUE;
  }

  event void ReportSend.sendDone(message_t* msg, error_t err) {
    reportBusy = FALSE;
  }
}
