#include "TestRadioControl.h"

/* Steps, with what TEP 115/116 expect of each:
 *   0 send while the radio is off              EOFF
 *   1 start                                    SUCCESS
 *   2 start again before startDone             EBUSY
 *   3 stop before startDone                    EBUSY
 *   4 startDone                                SUCCESS
 *   5 start when on                            EALREADY
 *   6 send of TOSH_DATA_LENGTH + 1 bytes       ESIZE
 *   7 send                                     SUCCESS
 *   8 the same send again before sendDone      EBUSY
 *   9 stop with the send pending               EBUSY
 *  10 sendDone                                 SUCCESS
 *  11 stop                                     SUCCESS
 *  12 start before stopDone                    EBUSY
 *  13 stopDone                                 SUCCESS
 *  14 stop when off                            EALREADY
 *  15 start                                    SUCCESS
 *  16 startDone                                SUCCESS
 * Every 500 ms the results so far go out over serial. */
module TestRadioControlC @safe() {
  uses {
    interface Boot;
    interface SplitControl as RadioControl;
    interface AMSend as RadioSend;
    interface SplitControl as SerialControl;
    interface AMSend as ReportSend;
    interface Timer<TMilli> as ReportTimer;
  }
}
implementation {
  message_t frame, reportMsg;
  uint8_t steps;
  uint8_t results[TEST_RADIO_STEPS];
  uint8_t starts;
  bool reporting;

  void record(error_t e) {
    if (steps < TEST_RADIO_STEPS)
      results[steps++] = e;
  }

  error_t send(uint8_t len) {
    return call RadioSend.send(AM_BROADCAST_ADDR, &frame, len);
  }

  event void Boot.booted() {
    call SerialControl.start();
    call ReportTimer.startPeriodic(500);
    record(send(2));
    record(call RadioControl.start());
    record(call RadioControl.start());
    record(call RadioControl.stop());
  }

  event void RadioControl.startDone(error_t e) {
    record(e);
    if (++starts > 1)
      return;
    record(call RadioControl.start());
    record(send(TOSH_DATA_LENGTH + 1));
    record(send(2));
    record(send(2));
    record(call RadioControl.stop());
  }

  event void RadioSend.sendDone(message_t* msg, error_t e) {
    record(e);
    record(call RadioControl.stop());
    record(call RadioControl.start());
  }

  event void RadioControl.stopDone(error_t e) {
    record(e);
    record(call RadioControl.stop());
    record(call RadioControl.start());
  }

  event void SerialControl.startDone(error_t e) { }
  event void SerialControl.stopDone(error_t e) { }

  event void ReportTimer.fired() {
    test_radio_result_t* r = call ReportSend.getPayload(&reportMsg, sizeof(test_radio_result_t));
    uint8_t i;
    if (reporting || r == NULL)
      return;
    r->steps = steps;
    for (i = 0; i < TEST_RADIO_STEPS; i++)
      r->result[i] = i < steps ? results[i] : 0xFF;
    if (call ReportSend.send(AM_BROADCAST_ADDR, &reportMsg, sizeof(test_radio_result_t)) == SUCCESS)
      reporting = TRUE;
  }

  event void ReportSend.sendDone(message_t* msg, error_t e) {
    reporting = FALSE;
  }
}
