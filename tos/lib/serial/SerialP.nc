#include "Serial.h"
#include "crc.h"

/* The TEP 113 protocol over the HDLC stream, as TinyOS 2.1.2 frames it.
 * Mote to PC: 7E | 45 | dispatch | bytes | CRC lo, hi | 7E, best effort, no
 * sequence byte. PC to mote: 7E | 44 | seq | dispatch | bytes | CRC | 7E,
 * answered by 7E | 43 | seq | CRC | 7E; a 45 frame is taken without an ack.
 * The CRC is CRC-16/XMODEM over the unescaped bytes between the flags. An ack
 * goes out before the next data frame. Corrupt or oversized frames are
 * dropped and the receiver waits for the next flag. */
module SerialP @safe() {
  provides {
    interface SplitControl;
    interface SerialFrame;
  }
  uses {
    interface HdlcStream;
    interface UartStream;
    interface StdControl as UartControl;
  }
}
implementation {
  enum {
    RX_MAX = 2 + 1 + sizeof(message_header_t) + TOSH_DATA_LENGTH + 2,
  };

  /* What the transmitter is doing, in the order a frame goes out. */
  enum { TX_IDLE, TX_FLAG_OPEN, TX_PROTO, TX_SEQ, TX_DISPATCH, TX_BYTES, TX_CRC_LO,
         TX_CRC_HI, TX_FLAG_CLOSE };

  bool on;
  uint8_t txState;
  bool txIsAck;
  uint8_t txProto;
  uint8_t txSeq;
  uint8_t txDispatch;
  uint8_t* txBytes;
  uint8_t txLen;
  uint8_t txIndex;
  uint16_t txCrc;
  bool dataWaiting;        /* a data frame is accepted and not yet on the wire */
  bool ackWaiting;
  uint8_t ackSeq;

  uint8_t rxBuf[RX_MAX];
  uint8_t rxLen;
  uint16_t rxCrc;          /* over rxBuf[0 .. rxLen - 3]: all but the last two bytes */
  bool rxOverflow;
  bool rxLocked;           /* rxBuf holds a frame the deliver task has not read */

  void rxReset() {
    rxLen = 0;
    rxCrc = 0;
    rxOverflow = FALSE;
  }

  task void startDoneTask() { signal SplitControl.startDone(SUCCESS); }
  task void stopDoneTask() { signal SplitControl.stopDone(SUCCESS); }
  task void sendDoneTask() { signal SerialFrame.sendDone(SUCCESS); }
  task void sendFailedTask() { signal SerialFrame.sendDone(FAIL); }

  void startFrame();

  /* Puts out the next piece of the current frame; called when the previous
   * one is done. */
  void txNext() {
    uint8_t b = 0;
    bool delimiter = FALSE;
    error_t err;

    switch (txState) {
    case TX_FLAG_OPEN:
      txState = TX_PROTO; b = txProto; break;
    case TX_PROTO:
      if (txIsAck) { txState = TX_SEQ; b = txSeq; }
      else { txState = TX_DISPATCH; b = txDispatch; }
      break;
    case TX_SEQ:
      txState = TX_CRC_LO; b = (uint8_t)txCrc; break;
    case TX_DISPATCH:
      if (txLen > 0) { txState = TX_BYTES; txIndex = 0; b = txBytes[0]; }
      else { txState = TX_CRC_LO; b = (uint8_t)txCrc; }
      break;
    case TX_BYTES:
      if (++txIndex < txLen) b = txBytes[txIndex];
      else { txState = TX_CRC_LO; b = (uint8_t)txCrc; }
      break;
    case TX_CRC_LO:
      txState = TX_CRC_HI; b = (uint8_t)(txCrc >> 8); break;
    case TX_CRC_HI:
      txState = TX_FLAG_CLOSE; delimiter = TRUE; break;
    case TX_FLAG_CLOSE:
      txState = TX_IDLE;
      if (!txIsAck) {
        dataWaiting = FALSE;
        post sendDoneTask();
      }
      startFrame();
      return;
    default:
      return;
    }
    /* Fold every byte before the CRC; the CRC bytes themselves are not. */
    if (txState == TX_PROTO || txState == TX_SEQ || txState == TX_DISPATCH || txState == TX_BYTES)
      txCrc = crcByte(txCrc, b);
    err = delimiter ? call HdlcStream.putDelimiter() : call HdlcStream.putData(b);
    if (err != SUCCESS) {
      txState = TX_IDLE;
      if (!txIsAck) {
        dataWaiting = FALSE;
        post sendFailedTask();
      }
    }
  }

  /* Starts the ack if one is owed, else the waiting data frame, if idle. */
  void startFrame() {
    if (txState != TX_IDLE || !on)
      return;
    if (ackWaiting) {
      ackWaiting = FALSE;
      txIsAck = TRUE;
      txProto = SERIAL_PROTO_ACK;
      txSeq = ackSeq;
    } else if (dataWaiting) {
      txIsAck = FALSE;
      txProto = SERIAL_PROTO_PACKET_NOACK;
    } else {
      return;
    }
    txCrc = 0;
    txState = TX_FLAG_OPEN;
    if (call HdlcStream.putDelimiter() != SUCCESS) {
      txState = TX_IDLE;
      if (!txIsAck) {
        dataWaiting = FALSE;
        post sendFailedTask();
      }
    }
  }

  async event void HdlcStream.putDone(error_t error) {
    atomic txNext();
  }

  command error_t SplitControl.start() {
    error_t err;
    if (on)
      return EALREADY;
    err = call UartControl.start();
    if (err != SUCCESS)
      return err;
    call UartStream.enableReceiveInterrupt();
    atomic {
      on = TRUE;
      rxReset();
      rxLocked = FALSE;
    }
    post startDoneTask();
    return SUCCESS;
  }

  command error_t SplitControl.stop() {
    if (!on)
      return EALREADY;
    atomic {
      if (txState != TX_IDLE || dataWaiting)
        return EBUSY;
      on = FALSE;
    }
    call UartStream.disableReceiveInterrupt();
    call UartControl.stop();
    post stopDoneTask();
    return SUCCESS;
  }

  command error_t SerialFrame.send(uint8_t dispatch, uint8_t* bytes, uint8_t len) {
    atomic {
      if (!on)
        return EOFF;
      if (dataWaiting)
        return EBUSY;
      dataWaiting = TRUE;
      txDispatch = dispatch;
      txBytes = bytes;
      txLen = len;
      startFrame();
    }
    return SUCCESS;
  }

  task void deliverTask() {
    uint8_t proto, len;
    uint8_t* start;
    atomic {
      proto = rxBuf[0];
      start = proto == SERIAL_PROTO_PACKET_ACK ? rxBuf + 2 : rxBuf + 1;
      len = rxLen - 2 - (start - rxBuf);   /* less CRC and header bytes */
    }
    signal SerialFrame.received(start[0], start + 1, len - 1);
    atomic {
      rxLocked = FALSE;
      rxReset();
    }
  }

  async event void HdlcStream.delimiterReceived() {
    uint8_t proto, minLen;

    atomic {
      if (rxLocked)
        return;
      if (rxOverflow || rxLen < 4) {
        rxReset();
        return;
      }
      proto = rxBuf[0];
      minLen = proto == SERIAL_PROTO_PACKET_ACK ? 5 : 4;   /* proto, [seq], dispatch, CRC */
      if (rxCrc != (rxBuf[rxLen - 2] | ((uint16_t)rxBuf[rxLen - 1] << 8)) || rxLen < minLen
          || (proto != SERIAL_PROTO_PACKET_ACK && proto != SERIAL_PROTO_PACKET_NOACK)) {
        rxReset();
        return;
      }
      if (proto == SERIAL_PROTO_PACKET_ACK) {
        ackSeq = rxBuf[1];
        ackWaiting = TRUE;
        startFrame();
      }
      rxLocked = TRUE;
    }
    post deliverTask();
  }

  /* The CRC is folded in as bytes arrive, two bytes behind (the last two are
   * the CRC itself), so that the flag's interrupt does not have to run it
   * over the whole frame while the UART's two-byte buffer fills. */
  async event void HdlcStream.dataReceived(uint8_t b) {
    atomic {
      if (rxLocked)
        return;
      if (rxLen < RX_MAX) {
        if (rxLen >= 2)
          rxCrc = crcByte(rxCrc, rxBuf[rxLen - 2]);
        rxBuf[rxLen++] = b;
      } else {
        rxOverflow = TRUE;
      }
    }
  }

  async event void UartStream.sendDone(uint8_t* buf, uint16_t len, error_t error) { }
  async event void UartStream.receivedByte(uint8_t b) { }
  async event void UartStream.receiveDone(uint8_t* buf, uint16_t len, error_t error) { }

  default event void SerialFrame.received(uint8_t dispatch, uint8_t* bytes, uint8_t len) { }
}
