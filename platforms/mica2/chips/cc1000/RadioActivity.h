#ifndef RADIO_ACTIVITY_H
#define RADIO_ACTIVITY_H

/* RadioActivity.changed's states. */
enum {
  RADIO_ACTIVITY_OFF = 0,
  RADIO_ACTIVITY_RX = 1,
  RADIO_ACTIVITY_TX = 2,
};

#endif
