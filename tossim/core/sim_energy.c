#include <stdlib.h>
#include <string.h>

#include "sim_energy.h"

typedef struct {
  uint8_t powered;
  uint8_t radio;
  uint8_t leds;
  uint8_t on;                      /* wake-up sources (Mica2SleepRule.h) */
  sim_time_t mode_since;
  sim_time_t mode_ticks[MICA2_MODES];
  sim_time_t powered_since;
  sim_time_t radio_since;
  sim_time_t leds_since;
  sim_time_t powered_ticks;
  sim_time_t radio_ticks[3];
  sim_time_t led_ticks[3];
  uint64_t events;
} ledger_t;

static ledger_t *ledgers;
static uint32_t cycles_per_event = 500;

int sim_energy_init(int motes)
{
  free(ledgers);
  ledgers = calloc((size_t)motes, sizeof *ledgers);
  if (!ledgers) {
    sim_set_error("out of memory for the energy ledger");
    return -1;
  }
  return 0;
}

void sim_energy_set_cycles_per_event(uint32_t cycles) { cycles_per_event = cycles; }
uint32_t sim_energy_cycles_per_event(void) { return cycles_per_event; }

static void close_radio(ledger_t *l, sim_time_t t)
{
  l->radio_ticks[l->radio] += t - l->radio_since;
  l->radio_since = t;
}

static uint8_t mode_of(const ledger_t *l)
{
  return mica2_sleep_mode_for(l->on | MICA2_ON_TIMER0);
}

static void close_mode(ledger_t *l, sim_time_t t)
{
  if (l->powered)
    l->mode_ticks[mode_of(l)] += t - l->mode_since;
  l->mode_since = t;
}

static void close_leds(ledger_t *l, sim_time_t t)
{
  for (int i = 0; i < 3; i++)
    if (l->leds & (1u << i))
      l->led_ticks[i] += t - l->leds_since;
  l->leds_since = t;
}

void sim_energy_power(int mote, int on)
{
  ledger_t *l = &ledgers[mote];
  sim_time_t t = sim_time();
  if (on == l->powered)
    return;
  close_radio(l, t);
  close_leds(l, t);
  close_mode(l, t);
  if (on) {
    l->powered_since = t;
  } else {
    l->powered_ticks += t - l->powered_since;
    l->radio = SIM_RADIO_OFF;
    l->leds = 0;
    l->on = 0;
  }
  l->powered = (uint8_t)on;
}

void sim_energy_cpu_event(int mote) { ledgers[mote].events++; }

void sim_energy_radio(int mote, sim_radio_state_t state)
{
  ledger_t *l = &ledgers[mote];
  close_radio(l, sim_time());
  l->radio = (uint8_t)state;
}

void sim_energy_leds(int mote, uint8_t on_mask)
{
  ledger_t *l = &ledgers[mote];
  close_leds(l, sim_time());
  l->leds = on_mask & 7;
}

void sim_energy_wake_source(int mote, uint8_t source, int on)
{
  ledger_t *l = &ledgers[mote];
  uint8_t now = on ? (uint8_t)(l->on | source) : (uint8_t)(l->on & ~source);
  if (now == l->on)
    return;
  close_mode(l, sim_time());
  l->on = now;
}

static const double mode_ma[MICA2_MODES] = {
  [MICA2_MODE_IDLE] = SIM_MA_CPU_IDLE,
  [MICA2_MODE_ADC_NR] = 1.0,
  [MICA2_MODE_POWER_DOWN] = 0.103,
  [MICA2_MODE_POWER_SAVE] = SIM_MA_CPU_POWER_SAVE,
  [MICA2_MODE_STANDBY] = 0.216,
  [MICA2_MODE_EXT_STANDBY] = 0.223,
};

void sim_energy_report(int mote, sim_energy_report_t *r)
{
  ledger_t *l = &ledgers[mote];
  sim_time_t t = sim_time();
  const double tick = 1.0 / (double)SIM_TICKS_PER_SEC;

  close_radio(l, t);
  close_leds(l, t);
  close_mode(l, t);
  double powered = (double)(l->powered_ticks + (l->powered ? t - l->powered_since : 0)) * tick;
  if (l->powered) {
    l->powered_ticks += t - l->powered_since;
    l->powered_since = t;
  }

  memset(r, 0, sizeof *r);
  r->cpu_active_s = (double)l->events * cycles_per_event / SIM_CPU_HZ;
  if (r->cpu_active_s > powered)
    r->cpu_active_s = powered;
  r->cpu_sleep_s = powered - r->cpu_active_s;
  double moded = 0;
  for (int i = 0; i < MICA2_MODES; i++)
    moded += (double)l->mode_ticks[i] * tick;
  double asleep_share = moded > 0 ? r->cpu_sleep_s / moded : 0;
  double sleep_j = 0;
  for (int i = 0; i < MICA2_MODES; i++) {
    r->cpu_mode_s[i] = (double)l->mode_ticks[i] * tick * asleep_share;
    sleep_j += r->cpu_mode_s[i] * mode_ma[i];
  }
  r->radio_off_s = (double)l->radio_ticks[SIM_RADIO_OFF] * tick;
  r->radio_rx_s = (double)l->radio_ticks[SIM_RADIO_RX] * tick;
  r->radio_tx_s = (double)l->radio_ticks[SIM_RADIO_TX] * tick;
  for (int i = 0; i < 3; i++)
    r->led_s[i] = (double)l->led_ticks[i] * tick;

  const double v = SIM_VOLTAGE / 1000.0;   /* mA x V x s -> J */
  r->cpu_j = (r->cpu_active_s * SIM_MA_CPU_ACTIVE + sleep_j) * v;
  r->radio_j = (r->radio_rx_s * SIM_MA_RADIO_RX + r->radio_tx_s * SIM_MA_RADIO_TX) * v;
  r->led_j = (r->led_s[0] + r->led_s[1] + r->led_s[2]) * SIM_MA_LED * v;
  r->total_j = r->cpu_j + r->radio_j + r->led_j;
}
