#ifndef TEST_ACTIVITY_TIME_H
#define TEST_ACTIVITY_TIME_H

/* ActivityTime on a mote whose CPU and radio follow a known schedule, each
 * phase ACTIVITY_PHASE_MS (1/1024 s) long:
 *   0  radio off (with the serial port off too, the MCU sleeps in
 *      power-save between busy spells)
 *   1  radio on, listening
 *   2  radio on, a frame broadcast every ACTIVITY_SEND_MS
 *   3  radio off
 * then everything stops: no busy work, the radio off, one last report
 * (final = 1) ACTIVITY_TAIL_MS later, and nothing more. Throughout the four
 * phases a busy spell of ACTIVITY_BUSY_US (longer than a lap of Timer3,
 * 8.9 ms) runs in a task every ACTIVITY_BUSY_MS, and every
 * ACTIVITY_REPORT_MS the three ActivityTime values are read, and sent over
 * serial ACTIVITY_SERIAL_DELAY_MS later (the port is on only for that).
 * All timers count from one instant at boot: the values are read
 * ACTIVITY_REPORT_OFFSET_MS into a report period, half a period off the
 * phase changes and 32 ms after a busy spell began (and a frame was sent),
 * so that the 32 ms after a reading are the same quiet stretch in every
 * phase. Mica2 only (it busy-waits with BusyWaitMicroC);
 * -DACTIVITY_NO_METER builds it without ActivityTimeC (every value 0), to
 * measure what the meter costs. */

enum {
  AM_ACTIVITY_FRAME = 20,
  AM_ACTIVITY_TIME_REPORT = 21,
  ACTIVITY_PHASES = 4,
};

#ifndef ACTIVITY_PHASE_MS
#define ACTIVITY_PHASE_MS 4096
#endif
#ifndef ACTIVITY_BUSY_MS
#define ACTIVITY_BUSY_MS 128
#endif
#ifndef ACTIVITY_BUSY_US
#define ACTIVITY_BUSY_US 12000
#endif
#ifndef ACTIVITY_SEND_MS
#define ACTIVITY_SEND_MS 64
#endif
#ifndef ACTIVITY_REPORT_MS
#define ACTIVITY_REPORT_MS 1024
#endif
#ifndef ACTIVITY_REPORT_OFFSET_MS
#define ACTIVITY_REPORT_OFFSET_MS 544
#endif
#ifndef ACTIVITY_SERIAL_DELAY_MS
#define ACTIVITY_SERIAL_DELAY_MS 64
#endif
#ifndef ACTIVITY_TAIL_MS
#define ACTIVITY_TAIL_MS 256
#endif

typedef nx_struct activity_frame {
  nx_uint16_t counter;
} activity_frame_t;

typedef nx_struct activity_time_report {
  nx_uint16_t node;
  nx_uint16_t seq;
  nx_uint8_t phase;         /* ACTIVITY_PHASES once everything has stopped */
  nx_uint8_t final;
  nx_uint32_t local_ms;     /* LocalTime (1/1024 s) when the values were read */
  nx_uint32_t cpu_ms;
  nx_uint32_t radio_tx_ms;
  nx_uint32_t radio_rx_ms;
  nx_uint16_t sent;         /* frames sent */
  nx_uint16_t received;     /* frames heard */
} activity_time_report_t;

#endif
