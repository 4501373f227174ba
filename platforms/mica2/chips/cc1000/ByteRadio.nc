/* Between the byte-level packet engine (CC1000SendReceiveP) and the medium
 * access control above it (CC1000CsmaP). */
interface ByteRadio {
  /* MAC -> engine: the radio is in receive mode, listen for frames. */
  async command void listen();
  /* MAC -> engine: the radio goes down; stop the byte interrupt. */
  async command void off();
  /* MAC -> engine: the channel is clear, send the waiting frame now. */
  async command void cts();
  /* MAC -> engine: the channel stayed busy; the waiting frame fails with
   * EBUSY. */
  async command void giveUp();
  /* TRUE while a frame (or an ack) is being received or sent. */
  async command bool syncing();

  /* engine -> MAC: a frame waits to be sent. */
  event void rts(message_t* msg);
  /* engine -> MAC: one byte heard while listening outside a frame; preamble
   * when it belonged to a preamble. */
  async event void idleByte(bool preamble);
  /* engine -> MAC: a frame's sync word was found; and the frame has ended. */
  async event void rx();
  async event void rxDone();
  /* engine -> MAC: the frame (and its ack window) is over. */
  async event void sendDone();
}
