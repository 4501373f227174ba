/* How long, since boot, the CPU has been active and the radio has been
 * transmitting and receiving (listening included), in milliseconds: the
 * inputs of an energy estimate that a mote can report about itself;
 * ACTIVITY_TIME_UNKNOWN when the platform cannot tell (the simulator's CPU
 * time without a charge table). Not a TinyOS 2.1.2 interface; each platform
 * provides ActivityTimeC. */
#ifndef ACTIVITY_TIME_UNKNOWN
#define ACTIVITY_TIME_UNKNOWN 0xFFFFFFFFUL
#endif

interface ActivityTime {
  async command uint32_t cpuActiveMs();
  async command uint32_t radioTxMs();
  async command uint32_t radioRxMs();
}
