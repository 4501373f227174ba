/* TEP 114 low-latency read: the value comes in interrupt context. */
interface ReadNow<val_t> {
  async command error_t read();
  async event void readDone(error_t result, val_t val);
}
