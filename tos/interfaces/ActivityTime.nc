/* How long, since boot, the CPU has been active and the radio has been
 * transmitting and receiving (listening included), in milliseconds: the
 * inputs of an energy estimate that a mote can report about itself. Not a
 * TinyOS 2.1.2 interface; each platform provides ActivityTimeC. */
interface ActivityTime {
  async command uint32_t cpuActiveMs();
  async command uint32_t radioTxMs();
  async command uint32_t radioRxMs();
}
