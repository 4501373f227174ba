#ifndef SIM_ENERGY_H
#define SIM_ENERGY_H

/* Per-mote energy ledger with the Mica2 currents measured for PowerTOSSIM
 * (platform.md section 2.1), at 3.0 V. Time in each state is kept exactly in
 * simulator ticks; joules are computed when asked. CPU active time is not
 * measured in the simulator: every event a mote handles is charged a fixed
 * number of CPU cycles at 7.3728 MHz. The rest of its powered time is spent
 * in the sleep mode the Mica2 would choose (Mica2SleepRule.h) from what is
 * on: IDLE while its UART is on or its radio listens or sends, otherwise
 * POWER_SAVE (Timer0 keeps running); active time is taken from the modes in
 * proportion to their time. */

#include "sim_core.h"
#include "../../platforms/mica2/Mica2SleepRule.h"

typedef enum { SIM_RADIO_OFF = 0, SIM_RADIO_RX = 1, SIM_RADIO_TX = 2 } sim_radio_state_t;

typedef struct {
  double cpu_active_s;
  double cpu_sleep_s;           /* the sum of cpu_mode_s */
  double radio_rx_s;
  double radio_tx_s;
  double radio_off_s;
  double led_s[3];
  double cpu_j, radio_j, led_j, total_j;
  double cpu_mode_s[MICA2_MODES]; /* asleep, by MCUCR mode number (Mica2SleepRule.h) */
} sim_energy_report_t;

#define SIM_VOLTAGE 3.0
#define SIM_CPU_HZ 7372800.0
#define SIM_MA_CPU_ACTIVE 8.0
#define SIM_MA_CPU_IDLE 3.2
#define SIM_MA_CPU_POWER_SAVE 0.110
#define SIM_MA_RADIO_RX 7.03
#define SIM_MA_RADIO_TX 8.47   /* PA_POW 0x0F, the 433 MHz preset's power */
#define SIM_MA_LED 2.2

int sim_energy_init(int motes);
void sim_energy_power(int mote, int on);
void sim_energy_cpu_event(int mote);
void sim_energy_radio(int mote, sim_radio_state_t state);
void sim_energy_leds(int mote, uint8_t on_mask);
/* A wake-up source (MICA2_ON_UART, MICA2_ON_SPI) switched on or off. */
void sim_energy_wake_source(int mote, uint8_t source, int on);
void sim_energy_set_cycles_per_event(uint32_t cycles);
uint32_t sim_energy_cycles_per_event(void);
void sim_energy_report(int mote, sim_energy_report_t *out);

#endif
