/* What both Mica2 harnesses (mica2-run, mica2-net) need to know of the
 * ATmega128 beyond simavr's core: the sleep mode the firmware chose, and
 * where simavr's reset state differs from the chip's. */
#ifndef MICA2_MCU_H
#define MICA2_MCU_H

#include <simavr/sim_avr.h>

/* Data-space addresses. */
#define MICA2_A_UCSR0B 0x2A
#define MICA2_A_MCUCR 0x55
#define MICA2_A_UCSR1B 0x9A

/* MCUCR's SM2..SM0 as a number (SM0 bit 3, SM1 bit 4, SM2 bit 2); 4 and 5
 * are reserved. */
enum { MICA2_SLEEP_MODES = 8 };
static const char *const mica2_sleep_names[MICA2_SLEEP_MODES] = {
	"idle", "adc_noise_reduction", "power_down", "power_save",
	"reserved4", "reserved5", "standby", "extended_standby",
};

static inline int mica2_sleep_mode(const avr_t *avr)
{
	uint8_t mcucr = avr->data[MICA2_A_MCUCR];
	return ((mcucr >> 2) & 1) << 2 | ((mcucr >> 4) & 1) << 1 | ((mcucr >> 3) & 1);
}

/* simavr's UART reset sets TXEN (for printf debugging); the chip resets
 * UCSR0B and UCSR1B to 0, and TinyOS's sleep-mode choice reads them (a UART
 * on means IDLE, not POWER_SAVE). Call after loading the firmware. */
static inline void mica2_reset_as_the_chip(avr_t *avr)
{
	avr->data[MICA2_A_UCSR0B] = 0;
	avr->data[MICA2_A_UCSR1B] = 0;
}

#endif
