#include "Serial.h"

/* Escapes 0x7E and 0x7D as 0x7D, byte ^ 0x20 on the way out and undoes it on
 * the way in. An escaped byte costs two UART writes before putDone. */
module HdlcTranslateP @safe() {
  provides interface HdlcStream;
  uses interface UartStream;
}
implementation {
  uint8_t txByte;
  uint8_t pending;      /* the second byte of an escape, if escaping */
  bool escapePending;
  bool rxEscaped;

  async command error_t HdlcStream.putDelimiter() {
    atomic {
      txByte = HDLC_FLAG_BYTE;
      escapePending = FALSE;
    }
    return call UartStream.send(&txByte, 1);
  }

  async command error_t HdlcStream.putData(uint8_t b) {
    atomic {
      if (b == HDLC_FLAG_BYTE || b == HDLC_CTLESC_BYTE) {
        txByte = HDLC_CTLESC_BYTE;
        pending = b ^ HDLC_ESC_XOR;
        escapePending = TRUE;
      } else {
        txByte = b;
        escapePending = FALSE;
      }
    }
    return call UartStream.send(&txByte, 1);
  }

  async event void UartStream.sendDone(uint8_t* buf, uint16_t len, error_t error) {
    bool more;
    atomic {
      more = escapePending && error == SUCCESS;
      if (more) {
        escapePending = FALSE;
        txByte = pending;
      }
    }
    if (more)
      error = call UartStream.send(&txByte, 1);
    if (!more || error != SUCCESS)
      signal HdlcStream.putDone(error);
  }

  async event void UartStream.receivedByte(uint8_t b) {
    if (b == HDLC_FLAG_BYTE) {
      atomic rxEscaped = FALSE;
      signal HdlcStream.delimiterReceived();
    } else if (b == HDLC_CTLESC_BYTE) {
      atomic rxEscaped = TRUE;
    } else {
      bool escaped;
      atomic {
        escaped = rxEscaped;
        rxEscaped = FALSE;
      }
      signal HdlcStream.dataReceived(escaped ? b ^ HDLC_ESC_XOR : b);
    }
  }

  async event void UartStream.receiveDone(uint8_t* buf, uint16_t len, error_t error) { }
}
