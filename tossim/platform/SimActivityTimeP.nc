#include "sim_energy.h"

module SimActivityTimeP @safe() {
  provides interface ActivityTime;
}
implementation {
  uint32_t toMs(double seconds) {
    if (!(seconds >= 0))
      return ACTIVITY_TIME_UNKNOWN;    /* NaN: no charge table loaded */
    return (uint32_t)(seconds * 1000.0);
  }

  async command uint32_t ActivityTime.cpuActiveMs() {
    sim_energy_report_t r;
    sim_energy_report(TOS_NODE_ID, &r);
    return toMs(r.cpu_active_s);
  }

  async command uint32_t ActivityTime.radioTxMs() {
    sim_energy_report_t r;
    sim_energy_report(TOS_NODE_ID, &r);
    return toMs(r.radio_tx_s);
  }

  async command uint32_t ActivityTime.radioRxMs() {
    sim_energy_report_t r;
    sim_energy_report(TOS_NODE_ID, &r);
    return toMs(r.radio_rx_s);
  }
}
