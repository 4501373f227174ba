#include "CC1000Const.h"
#include "CC1000Msg.h"
#include "crc.h"

/* The CC1000's byte-level packet engine: it runs in the SPI interrupt, one
 * call per radio byte, and owns the frame format.
 *
 * On air a frame is CC1K_PREAMBLE_LENGTH bytes of 0xAA, the sync word
 * 0x33 0xCC, the 7-byte header (dest, source, length, group, type), the
 * payload, the CRC-16 of header and payload (low byte first) and a few
 * flush bytes that let the CRC leave the chip whole. The receiver's data is
 * the complement of what was sent (the CC1000 mixes with its LO above the
 * channel), and its byte boundaries fall anywhere in the sender's bits: the
 * sync word is searched at every bit offset and the frame's bytes are
 * reassembled at the offset it was found at.
 *
 * A frame with a good CRC addressed to this mote (not broadcast) is
 * acknowledged at once: the receiver turns to transmit and sends
 * CC1K_ACK_LENGTH bytes ending in the ack pattern; the sender, having
 * turned back to receive after its flush bytes, looks for the pattern for
 * CC1K_ACK_SEARCH_BYTES bytes and marks the message acked if it comes.
 *
 * Frames longer than TOSH_DATA_LENGTH and frames with a bad CRC are
 * dropped. While a received frame waits for its task, new frames are not
 * picked up (the channel still counts as busy to the MAC). */
module CC1000SendReceiveP @safe() {
  provides {
    interface Init;
    interface Send;
    interface Receive;
    interface ByteRadio;
  }
  uses {
    interface HplCC1000Spi;
    interface CC1000Control;
    interface ActiveMessageAddress;
    interface ReadNow<uint16_t> as RssiRx;
  }
}
implementation {
  enum {
    S_INACTIVE,     /* radio off: zero, so that all-zero is the idle state */
    S_LISTEN,       /* outside any frame */
    S_SYNC,         /* a preamble heard: looking for the sync word */
    S_RX,           /* receiving a frame */
    S_ACK_TX,       /* sending the ack of the frame just received */
    S_TX,           /* sending a frame */
    S_TX_ACK_WAIT,  /* sent a unicast frame: looking for its ack */
  };

  enum {
    TX_PREAMBLE, TX_SYNC, TX_DATA, TX_CRC_LO, TX_CRC_HI, TX_FLUSH,
  };

  enum {
    ACK_PATTERN_AT = CC1K_ACK_LENGTH - 5,   /* 0xAB 0xBA 0x83, then 0xAA 0xAA */
    LENGTH_AT = 4,                          /* the length byte in the header */
  };

  uint8_t state, txPhase;
  uint8_t count;            /* bytes into the current phase */
  uint8_t preambleCount;
  uint32_t window;          /* the last received bytes, complemented */
  uint8_t rxShift;          /* bits of each byte that belong to the next one */
  uint8_t rxPrev;
  uint8_t rxIndex, rxTotal; /* bytes of header + payload received, expected */
  uint16_t crc, rxCrc;
  bool rxPending;           /* a received frame waits for its task */
  message_t rxBuffer;
  message_t* rxMsg;
  message_t* txMsg;
  error_t txResult;
  uint8_t txIndex, txTotal;

  task void deliver();
  task void sendDoneTask();

  command error_t Init.init() {
    atomic {
      rxMsg = &rxBuffer;
      txMsg = NULL;
      state = S_INACTIVE;
      rxPending = FALSE;
    }
    return SUCCESS;
  }

  /* The offset at which `word` ends in the last 24 bits heard: the number of
   * bits after it in the newest byte, or -1. */
  int8_t find(uint16_t word) {
    uint32_t w = window;
    int8_t shift;
    for (shift = 0; shift < 8; shift++) {
      if ((uint16_t)w == word)
        return shift;
      w >>= 1;
    }
    return -1;
  }

  void listen() {
    state = S_LISTEN;
    preambleCount = 0;
  }

  void toReceive() {
    call CC1000Control.rxMode();
    call HplCC1000Spi.rxMode();
  }

  /* The first byte goes into SPDR before the synthesizer's settling wait,
   * as the radio keeps clocking bytes through it; those clocked before the
   * amplifier is on are not radiated, and the preamble has bytes to spare. */
  void toTransmit(uint8_t first) {
    call HplCC1000Spi.writeByte(first);
    call HplCC1000Spi.txMode();
    call CC1000Control.txMode();
  }

  /* --- sending ------------------------------------------------------------ */

  command error_t Send.send(message_t* msg, uint8_t len) {
    atomic {
      if (state == S_INACTIVE)
        return EOFF;
      if (txMsg != NULL)
        return EBUSY;
      if (len > TOSH_DATA_LENGTH)
        return ESIZE;
      txMsg = msg;
      txResult = SUCCESS;
      txTotal = CC1K_HEADER_BYTES + len;
      cc1k_metadata(msg)->metadataBits &= ~CC1K_ACKED;
    }
    signal ByteRadio.rts(msg);
    return SUCCESS;
  }

  /* A frame handed to the MAC is always sent: there is nothing to cancel
   * (TEP 116 lets cancel fail). */
  command error_t Send.cancel(message_t* msg) {
    return FAIL;
  }

  command uint8_t Send.maxPayloadLength() { return TOSH_DATA_LENGTH; }

  command void* Send.getPayload(message_t* msg, uint8_t len) {
    return len <= TOSH_DATA_LENGTH ? (void*)msg->data : NULL;
  }

  async command void ByteRadio.cts() {
    if (state != S_LISTEN && state != S_SYNC)
      return;
    state = S_TX;
    txPhase = TX_PREAMBLE;
    count = 1;
    toTransmit(CC1K_PREAMBLE_BYTE);
  }

  void txFinished() {
    listen();
    post sendDoneTask();
    signal ByteRadio.sendDone();
  }

  void txByte() {
    uint8_t b;
    switch (txPhase) {
    case TX_PREAMBLE:
      if (count++ < CC1K_PREAMBLE_LENGTH) {
        call HplCC1000Spi.writeByte(CC1K_PREAMBLE_BYTE);
        return;
      }
      call HplCC1000Spi.writeByte(CC1K_SYNC_WORD >> 8);
      txPhase = TX_SYNC;
      return;
    case TX_SYNC:
      call HplCC1000Spi.writeByte(CC1K_SYNC_WORD & 0xFF);
      txPhase = TX_DATA;
      txIndex = 0;
      crc = 0;
      return;
    case TX_DATA:
      b = ((uint8_t*)cc1k_header(txMsg))[txIndex++];
      crc = crcByte(crc, b);
      call HplCC1000Spi.writeByte(b);
      if (txIndex == txTotal)
        txPhase = TX_CRC_LO;
      return;
    case TX_CRC_LO:
      call HplCC1000Spi.writeByte((uint8_t)crc);
      txPhase = TX_CRC_HI;
      return;
    case TX_CRC_HI:
      call HplCC1000Spi.writeByte((uint8_t)(crc >> 8));
      txPhase = TX_FLUSH;
      count = 0;
      return;
    default:
      /* The byte written during the previous interrupt is only now going
       * on air, so the last flush byte is the one cut short. */
      if (count++ < CC1K_FLUSH_BYTES) {
        call HplCC1000Spi.writeByte(CC1K_PREAMBLE_BYTE);
        return;
      }
      toReceive();
      if (cc1k_header(txMsg)->dest == AM_BROADCAST_ADDR) {
        txFinished();
        return;
      }
      state = S_TX_ACK_WAIT;
      count = 0;
      window = 0;
      return;
    }
  }

  void ackWaitByte(uint8_t data) {
    window = (window << 8) | data;
    if (find(CC1K_ACK_WORD) >= 0) {
      cc1k_metadata(txMsg)->metadataBits |= CC1K_ACKED;
      txFinished();
    } else if (++count >= CC1K_ACK_SEARCH_BYTES) {
      txFinished();
    }
  }

  async command void ByteRadio.giveUp() {
    if (txMsg == NULL || state == S_TX || state == S_TX_ACK_WAIT)
      return;
    txResult = EBUSY;
    post sendDoneTask();
  }

  task void sendDoneTask() {
    message_t* msg;
    error_t result;
    atomic {
      msg = txMsg;
      result = txResult;
      txMsg = NULL;
    }
    signal Send.sendDone(msg, result);
  }

  /* --- receiving ---------------------------------------------------------- */

  void rxEnded() {
    listen();
    signal ByteRadio.rxDone();
  }

  void listenByte(uint8_t data) {
    if (data == 0xAA || data == 0x55)
      preambleCount++;
    else
      preambleCount = 0;
    if (preambleCount > CC1K_VALID_PRECURSOR && !rxPending) {
      state = S_SYNC;
      count = 0;
      window = data;
    }
    signal ByteRadio.idleByte(preambleCount > CC1K_VALID_PRECURSOR);
  }

  void syncByte(uint8_t data) {
    int8_t shift;
    window = (window << 8) | data;
    shift = find(CC1K_SYNC_WORD);
    if (shift >= 0) {
      state = S_RX;
      rxShift = (uint8_t)shift;
      rxPrev = data;
      rxIndex = 0;
      rxTotal = CC1K_HEADER_BYTES;
      crc = 0;
      cc1k_metadata(rxMsg)->strength_or_preamble = 0;
      cc1k_metadata(rxMsg)->metadataBits = 0;
      signal ByteRadio.rx();
      call RssiRx.read();
      return;
    }
    /* The window for the sync word opens with the preamble's end: a long
     * run of preamble (one frame's flush bytes running into the next
     * frame's preamble, say) does not use it up. */
    if (data == 0xAA || data == 0x55)
      count = 0;
    else if (++count > CC1K_SYNC_SEARCH_BYTES) {
      listen();
      signal ByteRadio.idleByte(FALSE);
      return;
    }
    signal ByteRadio.idleByte(TRUE);
  }

  void frameReceived() {
    cc1000_header_t* h = cc1k_header(rxMsg);
    if (rxCrc != crc) {
      rxEnded();
      return;
    }
    rxPending = TRUE;
    post deliver();
    if (h->dest == call ActiveMessageAddress.amAddress() && h->dest != AM_BROADCAST_ADDR) {
      state = S_ACK_TX;
      count = 1;
      toTransmit(CC1K_PREAMBLE_BYTE);
      return;
    }
    rxEnded();
  }

  void rxByte(uint8_t data) {
    uint8_t b = (uint8_t)((((uint16_t)rxPrev << 8) | data) >> rxShift);
    rxPrev = data;
    if (rxIndex < rxTotal) {
      ((uint8_t*)cc1k_header(rxMsg))[rxIndex] = b;
      crc = crcByte(crc, b);
      if (rxIndex == LENGTH_AT) {
        if (b > TOSH_DATA_LENGTH) {
          rxEnded();
          return;
        }
        rxTotal = CC1K_HEADER_BYTES + b;
      }
      rxIndex++;
    } else if (rxIndex == rxTotal) {
      rxCrc = b;
      rxIndex++;
    } else {
      rxCrc |= (uint16_t)b << 8;
      frameReceived();
    }
  }

  void ackTxByte() {
    uint8_t b = CC1K_PREAMBLE_BYTE;
    if (count == CC1K_ACK_LENGTH) {
      toReceive();
      rxEnded();
      return;
    }
    if (count == ACK_PATTERN_AT)
      b = 0xAB;
    else if (count == ACK_PATTERN_AT + 1)
      b = CC1K_ACK_WORD >> 8;
    else if (count == ACK_PATTERN_AT + 2)
      b = CC1K_ACK_WORD & 0xFF;
    count++;
    call HplCC1000Spi.writeByte(b);
  }

  async event void RssiRx.readDone(error_t result, uint16_t value) {
    if (result == SUCCESS && state == S_RX)
      cc1k_metadata(rxMsg)->strength_or_preamble = (int16_t)value;
  }

  task void deliver() {
    message_t* msg;
    uint8_t len;
    atomic {
      msg = rxMsg;
      len = cc1k_header(msg)->length;
    }
    msg = signal Receive.receive(msg, msg->data, len);
    atomic {
      rxMsg = msg;
      rxPending = FALSE;
    }
  }

  /* --- the byte interrupt ------------------------------------------------- */

  async event void HplCC1000Spi.dataReady(uint8_t raw) {
    uint8_t data = (uint8_t)~raw;
    switch (state) {
    case S_LISTEN: listenByte(data); break;
    case S_SYNC: syncByte(data); break;
    case S_RX: rxByte(data); break;
    case S_ACK_TX: ackTxByte(); break;
    case S_TX: txByte(); break;
    case S_TX_ACK_WAIT: ackWaitByte(data); break;
    default: break;
    }
  }

  /* --- MAC control -------------------------------------------------------- */

  async command void ByteRadio.listen() {
    listen();
    call HplCC1000Spi.rxMode();
    call HplCC1000Spi.enableIntr();
  }

  async command void ByteRadio.off() {
    state = S_INACTIVE;
    call HplCC1000Spi.disableIntr();
  }

  async command bool ByteRadio.syncing() {
    return state != S_LISTEN && state != S_INACTIVE;
  }

  async event void ActiveMessageAddress.changed() { }

  default event void Send.sendDone(message_t* msg, error_t error) { }
  default event message_t* Receive.receive(message_t* msg, void* payload, uint8_t len) {
    return msg;
  }
}
