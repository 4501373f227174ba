#ifndef RADIO_COUNTER_H
#define RADIO_COUNTER_H

/* Every mote broadcasts its counter on a timer and counts what it hears, as
 * TinyOS's RadioCountToLeds does; it reports its tallies over serial.
 * Build options: -DRADIO_COUNT_DEST=N sends each counter to mote N alone
 * (a unicast, acknowledged by the link layer: `acked` counts the acks);
 * -DRADIO_COUNT_PERIOD_MS=0 makes a mote that only listens;
 * -DRADIO_COUNT_LIMIT=N stops sending after N counters, so that the reports
 * that follow hold final tallies. */

enum {
  AM_RADIO_COUNT_MSG = 6,
  AM_RADIO_COUNT_REPORT = 7,
};

#ifndef RADIO_COUNT_PERIOD_MS
#define RADIO_COUNT_PERIOD_MS 250
#endif

#ifndef RADIO_COUNT_DEST
#define RADIO_COUNT_DEST AM_BROADCAST_ADDR
#endif

#ifndef RADIO_COUNT_LIMIT
#define RADIO_COUNT_LIMIT 0   /* no limit */
#endif

#ifndef RADIO_COUNT_REPORT_MS
#define RADIO_COUNT_REPORT_MS 10240
#endif

typedef nx_struct radio_count_msg {
  nx_uint16_t counter;
} radio_count_msg_t;

typedef nx_struct radio_count_report {
  nx_uint16_t node;
  nx_uint32_t sent;
  nx_uint32_t send_failed;
  nx_uint32_t received;
  nx_uint16_t last_counter;
  nx_uint16_t last_source;
  nx_uint32_t acked;
} radio_count_report_t;

#endif
