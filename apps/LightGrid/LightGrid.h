#ifndef LIGHTGRID_APP_H
#define LIGHTGRID_APP_H

/* The serial reports of the light-grid application. Every
 * LIGHTGRID_REPORT_EVERY iterations (and after the last one) each mote sends
 * one lightgrid_status and then one lightgrid_traffic per message kind of its
 * learner. scripts/lightgrid decodes them with nescc-mig from these structs. */

/* (The iteration period, LIGHTGRID_PERIOD_MS, is set in LightGridP.nc: it
 * depends on the learner.) */
#ifndef LIGHTGRID_REPORT_EVERY
#define LIGHTGRID_REPORT_EVERY 1000
#endif
/* A mote calls itself settled when its greedy action has not changed for this
 * many iterations: all a mote can know about convergence on its own. */
#ifndef LIGHTGRID_SETTLED_AFTER
#define LIGHTGRID_SETTLED_AFTER 1000
#endif

enum {
  LIGHTGRID_STOP_RETRY_MS = 10,
  AM_LIGHTGRID_STATUS = 0x50,
  AM_LIGHTGRID_TRAFFIC = 0x51,
  LIGHTGRID_SETTLED = 1,      /* flags */
  LIGHTGRID_FINAL = 2,
};

typedef nx_struct lightgrid_status {
  nx_uint32_t iteration;      /* iterations completed (learnt) */
  nx_int32_t reward_total;    /* sum of the local rewards received, saturated */
  nx_uint32_t cpu_ms;         /* CPU active since boot */
  nx_uint32_t radio_tx_ms;
  nx_uint32_t radio_rx_ms;    /* receiving or listening */
  nx_uint16_t overruns;       /* iteration ticks skipped: the last update was still running */
  nx_uint8_t state;           /* the light class the mote is in now */
  nx_uint8_t action;          /* the level it chose last */
  nx_uint8_t greedy;          /* its greedy action in `state` */
  nx_uint8_t flags;
} lightgrid_status_t;

typedef nx_struct lightgrid_traffic {
  nx_uint32_t iteration;
  nx_uint8_t kind;            /* the learner's message kind */
  nx_uint32_t sent;
  nx_uint32_t received;
  nx_uint32_t missed;         /* waited for and not received in time */
  nx_uint32_t late;           /* received for an iteration already closed */
  nx_uint32_t duplicate;      /* received twice */
  nx_uint32_t bytes_sent;
  nx_uint32_t bytes_received;
} lightgrid_traffic_t;

#endif
