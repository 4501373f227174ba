#include "TestActivityTime.h"

module TestActivityTimeC @safe() {
  uses {
    interface Boot;
    interface ActivityTime;
    interface BusyWait<TMicro, uint16_t>;
    interface LocalTime<TMilli>;
    interface Timer<TMilli> as PhaseTimer;
    interface Timer<TMilli> as BusyTimer;
    interface Timer<TMilli> as SendTimer;
    interface Timer<TMilli> as ReportTimer;
    interface Timer<TMilli> as SerialTimer;
    interface SplitControl as RadioControl;
    interface AMSend as RadioSend;
    interface Receive as RadioReceive;
    interface SplitControl as SerialControl;
    interface AMSend as ReportSend;
  }
}
implementation {
  message_t frame;
  message_t report;
  bool sending;
  bool reporting;
  uint8_t phase;
  uint16_t seq;
  uint16_t counter;
  uint16_t sent;
  uint16_t received;

  /* The values are read as the report timer fires; the report goes out
   * ACTIVITY_SERIAL_DELAY_MS later, when the serial port has been started
   * for it (and is stopped again after), so that the moment the values
   * were read is followed by nothing but the schedule. */
  void readReport() {
    activity_time_report_t* r = call ReportSend.getPayload(&report, sizeof(activity_time_report_t));
    r->node = TOS_NODE_ID;
    r->seq = seq++;
    r->phase = phase;
    r->final = phase == ACTIVITY_PHASES;
    r->sent = sent;
    r->received = received;
    /* The radio's values first, the CPU's last. */
    r->radio_tx_ms = call ActivityTime.radioTxMs();
    r->radio_rx_ms = call ActivityTime.radioRxMs();
    r->local_ms = call LocalTime.get();
    r->cpu_ms = call ActivityTime.cpuActiveMs();
    reporting = TRUE;
    call SerialTimer.startOneShot(ACTIVITY_SERIAL_DELAY_MS);
  }

  /* Each phase begins ACTIVITY_PHASE_MS after the one before, from boot. */
  void enter(uint8_t p) {
    uint32_t begun = call PhaseTimer.gett0() + call PhaseTimer.getdt();
    phase = p;
    switch (p) {
      case 1:
        call RadioControl.start();
        break;
      case 2:
        call SendTimer.startPeriodicAt(begun, ACTIVITY_SEND_MS);
        break;
      case 3:
        call SendTimer.stop();
        call RadioControl.stop();
        break;
      default:
        /* The end: nothing runs from here on but the last report. */
        call BusyTimer.stop();
        call ReportTimer.startOneShotAt(begun, ACTIVITY_TAIL_MS);
        return;
    }
    call PhaseTimer.startOneShotAt(begun, ACTIVITY_PHASE_MS);
  }

  event void Boot.booted() {
    uint32_t t0 = call PhaseTimer.getNow();
    phase = 0;
    call PhaseTimer.startOneShotAt(t0, ACTIVITY_PHASE_MS);
    call BusyTimer.startPeriodicAt(t0, ACTIVITY_BUSY_MS);
    call ReportTimer.startPeriodicAt(t0 + ACTIVITY_REPORT_OFFSET_MS - ACTIVITY_REPORT_MS,
                                     ACTIVITY_REPORT_MS);
  }

  event void PhaseTimer.fired() { enter(phase + 1); }

  task void busy() { call BusyWait.wait(ACTIVITY_BUSY_US); }

  event void BusyTimer.fired() { post busy(); }

  event void SendTimer.fired() {
    activity_frame_t* m;
    if (sending)
      return;
    m = call RadioSend.getPayload(&frame, sizeof(activity_frame_t));
    m->counter = ++counter;
    if (call RadioSend.send(AM_BROADCAST_ADDR, &frame, sizeof(activity_frame_t)) == SUCCESS)
      sending = TRUE;
  }

  event void RadioSend.sendDone(message_t* msg, error_t err) {
    sending = FALSE;
    if (err == SUCCESS)
      sent++;
  }

  event message_t* RadioReceive.receive(message_t* msg, void* payload, uint8_t len) {
    received++;
    return msg;
  }

  event void ReportTimer.fired() {
    if (!reporting)
      readReport();
  }

  /* The serial port is on only to send a report (an enabled UART would
   * keep the MCU in IDLE). */
  event void SerialTimer.fired() {
    if (call SerialControl.start() != SUCCESS)
      reporting = FALSE;
  }

  event void SerialControl.startDone(error_t err) {
    if (err != SUCCESS
        || call ReportSend.send(AM_BROADCAST_ADDR, &report, sizeof(activity_time_report_t)) != SUCCESS) {
      reporting = FALSE;
      call SerialControl.stop();
    }
  }

  task void serialOff() {
    if (call SerialControl.stop() == EBUSY)
      post serialOff();
  }

  event void ReportSend.sendDone(message_t* msg, error_t err) {
    reporting = FALSE;
    post serialOff();
  }

  event void SerialControl.stopDone(error_t err) { }
  event void RadioControl.startDone(error_t err) { }
  event void RadioControl.stopDone(error_t err) { }
}
