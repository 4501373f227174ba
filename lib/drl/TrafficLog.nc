#include "Drl.h"

/* The counters Traffic keeps, for the application's serial reports. */
interface TrafficLog {
  command void read(uint8_t kind, drl_traffic_t* out);
}
