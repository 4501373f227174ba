/* TEP 114 split-phase sensor read. */
interface Read<val_t> {
  command error_t read();
  event void readDone(error_t result, val_t val);
}
