#ifndef SERIAL_COUNTER_H
#define SERIAL_COUNTER_H

/* A test firmware's message: a counter, sent over the serial link every
 * SERIAL_COUNTER_PERIOD_MS, starting at 0. */

enum {
  AM_SERIAL_COUNTER_MSG = 9,
};

#ifndef SERIAL_COUNTER_PERIOD_MS
#define SERIAL_COUNTER_PERIOD_MS 100
#endif

typedef nx_struct serial_counter_msg {
  nx_uint16_t counter;
} serial_counter_msg_t;

#endif
