/* HDLC-style byte stuffing (TEP 113): delimiters and data bytes go out and
 * come in separately, escapes are handled below this interface. */
interface HdlcStream {
  async command error_t putDelimiter();
  async command error_t putData(uint8_t byte);
  async event void putDone(error_t error);
  async event void delimiterReceived();
  async event void dataReceived(uint8_t byte);
}
