/* One serial packet of the TEP 113 protocol: a dispatch byte and its bytes;
 * the protocol byte, CRC and acknowledgements are handled below. */
interface SerialFrame {
  command error_t send(uint8_t dispatch, uint8_t* bytes, uint8_t len);
  event void sendDone(error_t error);
  /* bytes stay valid until the event returns. */
  event void received(uint8_t dispatch, uint8_t* bytes, uint8_t len);
}
