#include "SerialCounter.h"

module SerialCounterC @safe() {
  uses {
    interface Boot;
    interface Leds;
    interface Timer<TMilli> as SendTimer;
    interface SplitControl as SerialControl;
    interface AMSend;
    interface AMPacket;
    interface ActiveMessageAddress;
  }
}
implementation {
  message_t msg;
  bool busy;
  uint16_t counter;    /* the value the next message carries */

  event void Boot.booted() {
    call AMPacket.setSource(&msg, call ActiveMessageAddress.amAddress());
    call AMPacket.setGroup(&msg, call ActiveMessageAddress.amGroup());
    call SerialControl.start();
  }

  event void SerialControl.startDone(error_t err) {
    if (err == SUCCESS)
      call SendTimer.startPeriodic(SERIAL_COUNTER_PERIOD_MS);
    else
      call SerialControl.start();
  }

  event void SerialControl.stopDone(error_t err) { }

  /* A tick that finds the last message still going out is skipped; the
   * counter only moves on when a message has been handed to the stack, so
   * the values on the wire stay consecutive. */
  event void SendTimer.fired() {
    serial_counter_msg_t* m;
    if (busy)
      return;
    m = call AMSend.getPayload(&msg, sizeof(serial_counter_msg_t));
    if (m == NULL)
      return;
    m->counter = counter;
    if (call AMSend.send(AM_BROADCAST_ADDR, &msg, sizeof(serial_counter_msg_t)) == SUCCESS) {
      busy = TRUE;
      call Leds.set(counter & 7);
      counter++;
    }
  }

  event void AMSend.sendDone(message_t* m, error_t err) {
    busy = FALSE;
  }

  async event void ActiveMessageAddress.changed() { }
}
