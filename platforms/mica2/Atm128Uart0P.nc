#include "hardware.h"

/* UART0, the Mica2's serial port (through the MIB510): 57600 baud 8N1 in
 * double-speed mode, UBRR0 = 15 for the 7.3728 MHz crystal.
 *
 * The transmitter sends a buffer byte by byte on the transmit-complete
 * interrupt, so sendDone means the last byte has left the wire and the
 * UART may be stopped. Received bytes go to a pending receive() buffer,
 * or else to receivedByte while the receive interrupt is enabled. The UART
 * is off (and the MCU may sleep deeply) until StdControl.start. */
module Atm128Uart0P @safe() {
  provides {
    interface Init;
    interface StdControl;
    interface UartStream;
    interface UartByte;
  }
}
implementation {
  bool on;
  bool rxInterrupt;      /* receivedByte wanted */
  uint8_t* txBuf;        /* NULL: transmitter idle */
  uint16_t txLen;
  uint16_t txPos;
  uint8_t* rxBuf;        /* NULL: no receive() pending */
  uint16_t rxLen;
  uint16_t rxPos;

  enum {
    /* Blocking receive polls about eight times per byte time (10 bits). */
    BYTE_CYCLES = 10 * (MICA2_CPU_HZ / PLATFORM_BAUDRATE),
    POLL_LOOPS = BYTE_CYCLES / 8 / 4,
  };

  /* Receive interrupt on whenever someone takes the bytes. */
  void updateRxInterrupt() {
    if (on && (rxInterrupt || rxBuf != NULL))
      UCSR0B |= _BV(RXCIE0);
    else
      UCSR0B &= ~_BV(RXCIE0);
  }

  command error_t Init.init() {
    atomic {
      UCSR0B = 0;
      /* U2X0 first: the divisor means double-speed. Writing TXC0 clears a
       * stale transmit-complete flag. */
      UCSR0A = _BV(U2X0) | _BV(TXC0);
      UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);    /* asynchronous, 8 data bits, no parity, 1 stop */
      UBRR0H = (uint8_t)(MICA2_UBRR0 >> 8);
      UBRR0L = (uint8_t)MICA2_UBRR0;
    }
    return SUCCESS;
  }

  command error_t StdControl.start() {
    atomic {
      on = TRUE;
      UCSR0B |= _BV(RXEN0) | _BV(TXEN0);
      updateRxInterrupt();
    }
    return SUCCESS;
  }

  /* Stopping drops a transmission in progress; SerialP stops only when idle. */
  command error_t StdControl.stop() {
    atomic {
      on = FALSE;
      txBuf = NULL;
      rxBuf = NULL;
      UCSR0B = 0;
    }
    return SUCCESS;
  }

  async command error_t UartStream.send(uint8_t* buf, uint16_t len) {
    if (len == 0)
      return EINVAL;
    atomic {
      if (!on)
        return EOFF;
      if (txBuf != NULL)
        return EBUSY;
      txBuf = buf;
      txLen = len;
      txPos = 0;
      UCSR0A = _BV(U2X0) | _BV(TXC0);
      UDR0 = buf[0];
      UCSR0B |= _BV(TXCIE0);
    }
    return SUCCESS;
  }

  /* A byte has left the wire: send the next one, or report the buffer done.
   * The buffer is released before sendDone, so its handler may send again. */
  ATM128_ISR(USART0_TX_vect) {
    uint8_t* buf = txBuf;
    if (buf == NULL) {
      UCSR0B &= ~_BV(TXCIE0);
      return;
    }
    if (++txPos < txLen) {
      UDR0 = buf[txPos];
      return;
    }
    UCSR0B &= ~_BV(TXCIE0);
    txBuf = NULL;
    signal UartStream.sendDone(buf, txLen, SUCCESS);
  }

  ATM128_ISR(USART0_RX_vect) {
    uint8_t status = UCSR0A;
    uint8_t b = UDR0;
    if (status & _BV(FE0))
      return;                       /* a framing error: not a byte */
    if (rxBuf != NULL) {
      rxBuf[rxPos++] = b;
      if (rxPos == rxLen) {
        uint8_t* buf = rxBuf;
        rxBuf = NULL;
        updateRxInterrupt();
        signal UartStream.receiveDone(buf, rxLen, SUCCESS);
      }
    } else if (rxInterrupt) {
      signal UartStream.receivedByte(b);
    }
  }

  async command error_t UartStream.enableReceiveInterrupt() {
    atomic {
      rxInterrupt = TRUE;
      updateRxInterrupt();
    }
    return SUCCESS;
  }

  async command error_t UartStream.disableReceiveInterrupt() {
    atomic {
      rxInterrupt = FALSE;
      updateRxInterrupt();
    }
    return SUCCESS;
  }

  async command error_t UartStream.receive(uint8_t* buf, uint16_t len) {
    if (len == 0)
      return EINVAL;
    atomic {
      if (rxBuf != NULL)
        return EBUSY;
      rxBuf = buf;
      rxLen = len;
      rxPos = 0;
      updateRxInterrupt();
    }
    return SUCCESS;
  }

  /* Blocking send: returns when the byte has left the wire. Refused while a
   * UartStream transmission owns the transmitter. */
  async command error_t UartByte.send(uint8_t b) {
    atomic {
      if (!on)
        return EOFF;
      if (txBuf != NULL)
        return EBUSY;
      UCSR0A = _BV(U2X0) | _BV(TXC0);
      UDR0 = b;
    }
    while (!(UCSR0A & _BV(TXC0)))
      ;
    return SUCCESS;
  }

  /* Blocking receive with a timeout in byte times. Meant for use while the
   * receive interrupt is off, or the interrupt may take the byte first. */
  async command error_t UartByte.receive(uint8_t* b, uint8_t timeout) {
    uint16_t polls = (uint16_t)timeout * 8;
    bool running;
    atomic running = on;
    if (!running)
      return EOFF;
    for (;;) {
      if (UCSR0A & _BV(RXC0)) {
        *b = UDR0;
        return SUCCESS;
      }
      if (polls-- == 0)
        return FAIL;
      _delay_loop_2(POLL_LOOPS);
    }
  }

  default async event void UartStream.sendDone(uint8_t* buf, uint16_t len, error_t error) { }
  default async event void UartStream.receivedByte(uint8_t b) { }
  default async event void UartStream.receiveDone(uint8_t* buf, uint16_t len, error_t error) { }
}
