/* Clear-channel assessment on or off. Off, a frame goes out on the next
 * radio byte after it is sent, without backoff or listening first. */
interface CsmaControl {
  async command error_t enableCca();
  async command error_t disableCca();
}
