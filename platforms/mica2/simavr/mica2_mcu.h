/* What both Mica2 harnesses (mica2-run, mica2-net) need to know of the
 * ATmega128 beyond simavr's core: the sleep mode the firmware chose, and
 * where simavr's reset state differs from the chip's. */
#ifndef MICA2_MCU_H
#define MICA2_MCU_H

#include <simavr/sim_avr.h>

/* Data-space addresses. */
#define MICA2_A_UBRR0L 0x29
#define MICA2_A_UCSR0A 0x2B
#define MICA2_A_UCSR0B 0x2A
#define MICA2_A_UBRR0H 0x90
#define MICA2_A_UCSR0C 0x95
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

/* CPU cycles UART0 takes to shift one frame out, at its current settings:
 * start bit, 5-9 data bits (UCSZ), parity (UPM), 1 or 2 stop bits (USBS),
 * each 16 (8 with U2X) times UBRR + 1 cycles. */
static inline uint64_t mica2_uart0_frame_cycles(const avr_t *avr)
{
	static const int data_bits[8] = { 5, 6, 7, 8, 8, 8, 8, 9 };
	uint8_t a = avr->data[MICA2_A_UCSR0A], b = avr->data[MICA2_A_UCSR0B], c = avr->data[MICA2_A_UCSR0C];
	int ucsz = ((b >> 2) & 1) << 2 | ((c >> 1) & 3);
	int bits = 1 + data_bits[ucsz] + (((c >> 4) & 3) ? 1 : 0) + ((c >> 3) & 1 ? 2 : 1);
	uint32_t ubrr = ((uint32_t)(avr->data[MICA2_A_UBRR0H] & 0x0F) << 8) | avr->data[MICA2_A_UBRR0L];
	return (uint64_t)bits * ((a >> 1) & 1 ? 8 : 16) * (ubrr + 1);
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
