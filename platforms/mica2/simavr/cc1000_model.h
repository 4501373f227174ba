/*
 * cc1000_model: the CC1000 radio of one Mica2 as its MCU sees it through
 * the pins: the bit-banged configuration bus (PALE, PCLK, PDATA on port D),
 * the register file, calibration and the PLL lock line (CHP_OUT), and the
 * chip's power mode as MAIN selects it. No simulator types here: the
 * harness (mica2-net.c) feeds it port D levels with the CPU cycle, and hears
 * back through the callbacks what the MCU's pins must show.
 *
 * Register addresses and bit positions are the CC1000's (platform.md 1.8).
 */
#ifndef CC1000_MODEL_H
#define CC1000_MODEL_H

#include <stdint.h>

#define CC_MAIN      0x00
#define CC_FREQ_2A   0x01
#define CC_FREQ_1A   0x02
#define CC_FREQ_0A   0x03
#define CC_FREQ_2B   0x04
#define CC_FREQ_1B   0x05
#define CC_FREQ_0B   0x06
#define CC_FSEP1     0x07
#define CC_FSEP0     0x08
#define CC_CURRENT   0x09
#define CC_FRONT_END 0x0A
#define CC_PA_POW    0x0B
#define CC_PLL       0x0C
#define CC_LOCK      0x0D
#define CC_CAL       0x0E
#define CC_MODEM2    0x0F
#define CC_MODEM1    0x10
#define CC_MODEM0    0x11
#define CC_MATCH     0x12
#define CC_FSCTRL    0x13
#define CC_PRESCALER 0x1C
#define CC_TEST6     0x40
#define CC_TEST4     0x42
#define CC_TEST0     0x46
#define CC_NREGS     0x47

/* MAIN bits */
#define CC_MAIN_RXTX    0x80
#define CC_MAIN_F_REG   0x40
#define CC_MAIN_RX_PD   0x20
#define CC_MAIN_TX_PD   0x10
#define CC_MAIN_FS_PD   0x08
#define CC_MAIN_CORE_PD 0x04
#define CC_MAIN_BIAS_PD 0x02
#define CC_MAIN_RESET_N 0x01

/* CAL bits */
#define CC_CAL_START    0x80
#define CC_CAL_DUAL     0x40
#define CC_CAL_COMPLETE 0x08

/* The only modem setting modelled: BAUDRATE 5, Manchester, XOSC_FREQ 1
 * (14.7456 MHz crystal): 38.4 kBaud, 19.2 kbit/s of data. */
#define CC_MODEM0_MODELLED 0x55

#define CC_XTAL_HZ 14745600.0
#define CC_IF_HZ 150000.0

/* Port D pins of the configuration bus on the Mica2. */
#define CC_PIN_PALE  4
#define CC_PIN_PCLK  6
#define CC_PIN_PDATA 7

enum cc_mode {
	CC_MODE_POWER_DOWN,	/* CORE_PD = 1 */
	CC_MODE_CRYSTAL,	/* crystal oscillator only (BIAS_PD = 1) */
	CC_MODE_BIAS,		/* bias on; also synthesizer on without RX or TX */
	CC_MODE_RX,
	CC_MODE_TX,
	CC_NMODES
};

extern const char *const cc_mode_names[CC_NMODES];

struct cc1000;

struct cc1000_hooks {
	void *ctx;
	/* MAIN changed the power mode, at cycle `at`. */
	void (*mode_changed)(void *ctx, int old_mode, int new_mode, uint64_t at);
	/* A calibration started; call cc_calibration_done at cycle `done_at`. */
	void (*calibration_started)(void *ctx, uint64_t done_at);
	/* CHP_OUT (PA6) must now read `level`. */
	void (*lock_level)(void *ctx, int level);
	/* During a read, PDATA (PD7) must read `level`; level -1: released. */
	void (*pdata_level)(void *ctx, int level);
	/* A register access (for traces); write = 1 for a write. */
	void (*access)(void *ctx, int write, uint8_t addr, uint8_t value, uint64_t at);
	/* A write to a register other than MAIN and CAL (frequency, modem, ...). */
	void (*config_changed)(void *ctx, uint8_t addr, uint64_t at);
};

enum { CC_BUS_IDLE, CC_BUS_ADDRESS, CC_BUS_WRITE, CC_BUS_READ };

struct cc1000 {
	uint8_t reg[CC_NREGS];
	struct cc1000_hooks hooks;

	/* configuration bus */
	uint8_t pins;		/* last PALE/PCLK/PDATA levels seen (port D bits) */
	int bus;
	int nbits;
	uint8_t shift;
	uint8_t addr;
	uint8_t read_value;

	/* calibration and lock */
	int calibrating;
	int cal_sets;		/* which frequency sets (bit 0 A, bit 1 B) it calibrates */
	uint64_t cal_done_at;
	uint64_t cal_cycles;	/* CC_CALIBRATION_US in CPU cycles */
	int calibrated[2];	/* per frequency register set A, B */
	int lock;

	/* power modes */
	int mode;
	uint64_t mode_since;
	uint64_t mode_cycles[CC_NMODES];
	uint64_t pa_since;	/* start of the current PA_POW stretch in TX */
	uint64_t tx_cycles_by_pa[256];

	/* counters */
	uint64_t writes, reads, calibrations;
	int stopped;
};

/* Calibration time. The CC1000 datasheet's calibration-time figure could not
 * be retrieved here, so this is a named assumption of a few milliseconds:
 * TinyOS polls CAL_COMPLETE and does not depend on the exact figure. */
#define CC_CALIBRATION_US 3000

void cc_init(struct cc1000 *cc, const struct cc1000_hooks *hooks, uint64_t cycles_per_second);
/* Port D changed (its output register), at cycle `now`. */
void cc_port_d(struct cc1000 *cc, uint8_t portd, uint64_t now);
/* The calibration started earlier is over. */
void cc_calibration_done(struct cc1000 *cc, uint64_t now);
/* Closes the mode accounting at `now` (end of run, or the mote stopped). */
void cc_finish(struct cc1000 *cc, uint64_t now);
/* The MCU was reset (its reset pin, not the supply): its pins are inputs
 * and PORTD reads 0, so a bus transfer in progress is abandoned and PDATA
 * released. The CC1000 itself is not reset: on the Mica2 it has no reset
 * line from the MCU's reset and stays powered, so its registers, mode,
 * calibration and lock stay as they were (the firmware's boot resets and
 * programs it again). */
void cc_mcu_reset(struct cc1000 *cc);
/* The supply went off at `now` (the mote powered off): the chip is as at
 * power-on, MAIN 0x3E (power down), the other registers 0, uncalibrated,
 * no lock. Its counters stay. */
void cc_power_loss(struct cc1000 *cc, uint64_t now);

int cc_mode_of(uint8_t main);
/* RX channel and TX centre frequency in Hz from the current registers and
 * F_REG; 0 when REFDIV is 0. */
/* The channel a receiver on register set 0 (A) or 1 (B) hears, and the
 * centre of the two tones a transmitter on that set sends. */
double cc_rx_frequency_of(const struct cc1000 *cc, int set);
double cc_tx_frequency_of(const struct cc1000 *cc, int set);
double cc_rx_frequency(const struct cc1000 *cc);
double cc_tx_frequency(const struct cc1000 *cc);
int cc_modem_modelled(const struct cc1000 *cc);
int cc_valid_address(uint8_t addr);

#endif
