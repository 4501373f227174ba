#include "sim_serial.h"
#include "sim_energy.h"

/* UART0 in the simulator: written bytes go to the mote's capture at 57600
 * baud and sendDone comes when the last one has left; injected bytes arrive
 * as receive interrupts while the receiver is enabled. */
module SimUartP @safe() {
  provides {
    interface Init;
    interface StdControl;
    interface UartStream;
    interface UartByte;
  }
}
implementation {
  /* norace: the simulator runs one event at a time, so "interrupts" never
   * preempt the code that reads these. */
  norace bool on;
  norace bool rxInterrupt;
  norace uint8_t* txBuf;
  norace uint16_t txLen;
  uint8_t* rxBuf;
  uint16_t rxLen;
  uint16_t rxPos;
  sim_event_t txDoneEvent;

  void txDone(sim_event_t* e) {
    uint8_t* buf = txBuf;
    txBuf = NULL;
    signal UartStream.sendDone(buf, txLen, SUCCESS);
  }

  void byteArrived(uint8_t b) {
    if (!on)
      return;
    if (rxBuf != NULL) {
      rxBuf[rxPos++] = b;
      if (rxPos == rxLen) {
        uint8_t* buf = rxBuf;
        rxBuf = NULL;
        signal UartStream.receiveDone(buf, rxLen, SUCCESS);
      }
    } else if (rxInterrupt) {
      signal UartStream.receivedByte(b);
    }
  }

  command error_t Init.init() {
    sim_event_init(&txDoneEvent, SIM_EV_UART_TX, txDone);
    sim_serial_register(byteArrived);
    return SUCCESS;
  }

  /* A UART switched on keeps the Mica2 in IDLE between events. */
  command error_t StdControl.start() {
    on = TRUE;
    sim_energy_wake_source(TOS_NODE_ID, MICA2_ON_UART, 1);
    return SUCCESS;
  }

  command error_t StdControl.stop() {
    on = FALSE;
    sim_energy_wake_source(TOS_NODE_ID, MICA2_ON_UART, 0);
    return SUCCESS;
  }

  async command error_t UartStream.send(uint8_t* buf, uint16_t len) {
    if (!on)
      return EOFF;
    if (txBuf != NULL)
      return EBUSY;
    if (len == 0)
      return EINVAL;
    txBuf = buf;
    txLen = len;
    sim_queue_insert(&txDoneEvent, sim_serial_write(buf, len));
    return SUCCESS;
  }

  async command error_t UartStream.enableReceiveInterrupt() { rxInterrupt = TRUE; return SUCCESS; }
  async command error_t UartStream.disableReceiveInterrupt() { rxInterrupt = FALSE; return SUCCESS; }

  async command error_t UartStream.receive(uint8_t* buf, uint16_t len) {
    if (rxBuf != NULL)
      return EBUSY;
    if (len == 0)
      return EINVAL;
    rxBuf = buf;
    rxLen = len;
    rxPos = 0;
    return SUCCESS;
  }

  /* Blocking byte I/O has no wait in the simulator: the byte is on its way. */
  async command error_t UartByte.send(uint8_t b) {
    if (!on)
      return EOFF;
    sim_serial_write(&b, 1);
    return SUCCESS;
  }

  async command error_t UartByte.receive(uint8_t* b, uint8_t timeout) { return FAIL; }

  default async event void UartStream.sendDone(uint8_t* buf, uint16_t len, error_t error) { }
  default async event void UartStream.receivedByte(uint8_t b) { }
  default async event void UartStream.receiveDone(uint8_t* buf, uint16_t len, error_t error) { }
}
