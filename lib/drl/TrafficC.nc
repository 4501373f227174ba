#include "Drl.h"

module TrafficC @safe() {
  provides interface Traffic;
  provides interface TrafficLog;
}
implementation {
  /* One more than needed so that a learner with no messages still compiles. */
  drl_traffic_t counts[DRL_MESSAGE_KINDS + 1];

  command void Traffic.sent(uint8_t kind, uint8_t bytes) {
    if (kind < DRL_MESSAGE_KINDS) {
      counts[kind].sent++;
      counts[kind].bytesSent += bytes;
    }
  }

  command void Traffic.received(uint8_t kind, uint8_t bytes) {
    if (kind < DRL_MESSAGE_KINDS) {
      counts[kind].received++;
      counts[kind].bytesReceived += bytes;
    }
  }

  command void Traffic.missed(uint8_t kind, uint8_t count) {
    if (kind < DRL_MESSAGE_KINDS)
      counts[kind].missed += count;
  }

  command void Traffic.late(uint8_t kind) {
    if (kind < DRL_MESSAGE_KINDS)
      counts[kind].late++;
  }

  command void Traffic.duplicate(uint8_t kind) {
    if (kind < DRL_MESSAGE_KINDS)
      counts[kind].duplicate++;
  }

  command void Traffic.failed(uint8_t kind) {
    if (kind < DRL_MESSAGE_KINDS)
      counts[kind].failed++;
  }

  command void TrafficLog.read(uint8_t kind, drl_traffic_t* out) {
    if (kind < DRL_MESSAGE_KINDS)
      *out = counts[kind];
    else
      memset(out, 0, sizeof *out);
  }
}
