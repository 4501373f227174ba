/*
 * cc1000_model: the CC1000's configuration bus, registers, calibration,
 * lock line and power modes (see cc1000_model.h).
 *
 * The bus, as the Mica2's firmware drives it (platform.md 1.7): with PALE
 * low, 7 address bits MSB first and a read/write flag (1 = write), each bit
 * on PDATA sampled on a rising edge of PCLK; PALE goes high; then 8 data
 * bits MSB first. A write samples them on rising PCLK edges as before. A
 * read has the chip drive PDATA: the firmware makes PDATA an input and, per
 * bit, drives PCLK low, samples PDATA and drives PCLK high, so the model
 * puts the next bit (MSB first) on PDATA at every falling edge of PCLK.
 */
#include "cc1000_model.h"

#include <string.h>

const char *const cc_mode_names[CC_NMODES] = {
	"power_down", "crystal", "bias", "rx", "tx",
};

/* Assumed power-on value of MAIN: every block powered down, in reset. The
 * other registers start at 0 (the model does not depend on them until the
 * firmware writes them). */
#define MAIN_AT_POWER_ON 0x3E

int cc_valid_address(uint8_t addr)
{
	return addr <= 0x1C || (addr >= CC_TEST6 && addr <= CC_TEST0);
}

int cc_mode_of(uint8_t m)
{
	if (m & CC_MAIN_CORE_PD)
		return CC_MODE_POWER_DOWN;
	if (m & CC_MAIN_BIAS_PD)
		return CC_MODE_CRYSTAL;
	if (m & CC_MAIN_FS_PD)
		return CC_MODE_BIAS;
	if (m & CC_MAIN_RESET_N) {
		if ((m & CC_MAIN_RXTX) && !(m & CC_MAIN_TX_PD))
			return CC_MODE_TX;
		if (!(m & CC_MAIN_RXTX) && !(m & CC_MAIN_RX_PD))
			return CC_MODE_RX;
	}
	/* Synthesizer on (or held in reset) with neither RX nor TX: counted
	 * with the bias mode. */
	return CC_MODE_BIAS;
}

static double reference_hz(const struct cc1000 *cc)
{
	int refdiv = (cc->reg[CC_PLL] >> 3) & 0x0F;
	return refdiv ? CC_XTAL_HZ / refdiv : 0.0;
}

static uint32_t freq_word(const struct cc1000 *cc, int set)
{
	int base = set ? CC_FREQ_2B : CC_FREQ_2A;
	return (uint32_t)cc->reg[base] << 16 | (uint32_t)cc->reg[base + 1] << 8 | cc->reg[base + 2];
}

static int freq_set(const struct cc1000 *cc)
{
	return (cc->reg[CC_MAIN] & CC_MAIN_F_REG) ? 1 : 0;
}

double cc_rx_frequency_of(const struct cc1000 *cc, int set)
{
	double ref = reference_hz(cc);
	if (ref == 0.0)
		return 0.0;
	return ref * (freq_word(cc, set) + 8192.0) / 16384.0 - CC_IF_HZ;
}

double cc_tx_frequency_of(const struct cc1000 *cc, int set)
{
	double ref = reference_hz(cc);
	unsigned fsep = ((unsigned)cc->reg[CC_FSEP1] << 8 | cc->reg[CC_FSEP0]) & 0x7FF;
	if (ref == 0.0)
		return 0.0;
	return ref * (freq_word(cc, set) + fsep / 2.0 + 8192.0) / 16384.0;
}

double cc_rx_frequency(const struct cc1000 *cc)
{
	return cc_rx_frequency_of(cc, freq_set(cc));
}

double cc_tx_frequency(const struct cc1000 *cc)
{
	return cc_tx_frequency_of(cc, freq_set(cc));
}

int cc_modem_modelled(const struct cc1000 *cc)
{
	return (cc->reg[CC_MODEM0] & 0x7F) == CC_MODEM0_MODELLED;
}

static void update_lock(struct cc1000 *cc)
{
	uint8_t m = cc->reg[CC_MAIN];
	int synth_on = !(m & (CC_MAIN_CORE_PD | CC_MAIN_BIAS_PD | CC_MAIN_FS_PD));
	int lock = synth_on && !cc->calibrating && cc->calibrated[freq_set(cc)];
	if (lock != cc->lock) {
		cc->lock = lock;
		if (cc->hooks.lock_level)
			cc->hooks.lock_level(cc->hooks.ctx, lock);
	}
}

static void account(struct cc1000 *cc, uint64_t now)
{
	if (now > cc->mode_since)
		cc->mode_cycles[cc->mode] += now - cc->mode_since;
	cc->mode_since = now;
	if (cc->mode == CC_MODE_TX) {
		if (now > cc->pa_since)
			cc->tx_cycles_by_pa[cc->reg[CC_PA_POW]] += now - cc->pa_since;
		cc->pa_since = now;
	}
}

void cc_init(struct cc1000 *cc, const struct cc1000_hooks *hooks, uint64_t cycles_per_second)
{
	memset(cc, 0, sizeof(*cc));
	if (hooks)
		cc->hooks = *hooks;
	cc->reg[CC_MAIN] = MAIN_AT_POWER_ON;
	cc->mode = cc_mode_of(cc->reg[CC_MAIN]);
	cc->pins = 0;	/* port D after reset */
	cc->bus = CC_BUS_IDLE;
	cc->cal_cycles = cycles_per_second * CC_CALIBRATION_US / 1000000;
}

static void write_register(struct cc1000 *cc, uint8_t addr, uint8_t v, uint64_t now)
{
	cc->writes++;
	if (cc->hooks.access)
		cc->hooks.access(cc->hooks.ctx, 1, addr, v, now);
	if (!cc_valid_address(addr))
		return;
	switch (addr) {
	case CC_MAIN: {
		int old = cc->mode, mode = cc_mode_of(v);
		account(cc, now);
		cc->reg[CC_MAIN] = v;
		if (mode != old) {
			cc->mode = mode;
			cc->pa_since = now;
			if (cc->hooks.mode_changed)
				cc->hooks.mode_changed(cc->hooks.ctx, old, mode, now);
		}
		update_lock(cc);
		if (cc->hooks.config_changed)
			cc->hooks.config_changed(cc->hooks.ctx, addr, now);
		return;
	}
	case CC_CAL:
		/* CAL_COMPLETE is the chip's status bit, not the firmware's. */
		cc->reg[CC_CAL] = (v & ~CC_CAL_COMPLETE) | (cc->reg[CC_CAL] & CC_CAL_COMPLETE);
		if (v & CC_CAL_START) {
			if (!cc->calibrating) {
				cc->calibrating = 1;
				cc->calibrations++;
				cc->cal_sets = (v & CC_CAL_DUAL) ? 3 : 1 << freq_set(cc);
				cc->reg[CC_CAL] &= ~CC_CAL_COMPLETE;
				cc->cal_done_at = now + cc->cal_cycles;
				if (cc->hooks.calibration_started)
					cc->hooks.calibration_started(cc->hooks.ctx, cc->cal_done_at);
			}
		} else if (cc->calibrating) {
			/* CAL_START cleared before the end: calibration abandoned. */
			cc->calibrating = 0;
		}
		update_lock(cc);
		return;
	case CC_PA_POW:
		account(cc, now);
		cc->reg[addr] = v;
		break;
	case CC_FREQ_2A: case CC_FREQ_1A: case CC_FREQ_0A:
		cc->reg[addr] = v;
		cc->calibrated[0] = 0;
		update_lock(cc);
		break;
	case CC_FREQ_2B: case CC_FREQ_1B: case CC_FREQ_0B:
	case CC_FSEP1: case CC_FSEP0:
		cc->reg[addr] = v;
		cc->calibrated[1] = 0;
		update_lock(cc);
		break;
	case CC_PLL:
		cc->reg[addr] = v;
		cc->calibrated[0] = cc->calibrated[1] = 0;
		update_lock(cc);
		break;
	default:
		cc->reg[addr] = v;
		break;
	}
	if (cc->hooks.config_changed)
		cc->hooks.config_changed(cc->hooks.ctx, addr, now);
}

void cc_calibration_done(struct cc1000 *cc, uint64_t now)
{
	(void)now;
	if (!cc->calibrating)
		return;
	cc->calibrating = 0;
	cc->reg[CC_CAL] |= CC_CAL_COMPLETE;
	if (cc->cal_sets & 1)
		cc->calibrated[0] = 1;
	if (cc->cal_sets & 2)
		cc->calibrated[1] = 1;
	update_lock(cc);
}

static void drive_pdata(struct cc1000 *cc, int level)
{
	if (cc->hooks.pdata_level)
		cc->hooks.pdata_level(cc->hooks.ctx, level);
}

void cc_port_d(struct cc1000 *cc, uint8_t portd, uint64_t now)
{
	uint8_t pins = portd & (1 << CC_PIN_PALE | 1 << CC_PIN_PCLK | 1 << CC_PIN_PDATA);
	uint8_t changed = pins ^ cc->pins;
	int pale = (pins >> CC_PIN_PALE) & 1;
	int pclk = (pins >> CC_PIN_PCLK) & 1;
	int pdata = (pins >> CC_PIN_PDATA) & 1;

	cc->pins = pins;
	if (!changed || cc->stopped)
		return;

	if (changed & (1 << CC_PIN_PALE)) {
		if (cc->bus == CC_BUS_READ)
			drive_pdata(cc, -1);
		if (!pale) {
			/* PALE low: an address phase starts. */
			cc->bus = CC_BUS_ADDRESS;
			cc->nbits = 0;
			cc->shift = 0;
		} else if (cc->bus == CC_BUS_ADDRESS && cc->nbits >= 8) {
			cc->addr = cc->shift >> 1;
			cc->nbits = 0;
			if (cc->shift & 1) {
				cc->bus = CC_BUS_WRITE;
				cc->shift = 0;
			} else {
				cc->bus = CC_BUS_READ;
				cc->reads++;
				cc->read_value = cc_valid_address(cc->addr) ? cc->reg[cc->addr] : 0;
				if (cc->hooks.access)
					cc->hooks.access(cc->hooks.ctx, 0, cc->addr, cc->read_value, now);
			}
		} else {
			cc->bus = CC_BUS_IDLE;
		}
	}

	if (!(changed & (1 << CC_PIN_PCLK)))
		return;
	if (pclk) {
		/* rising edge: the bit on PDATA is valid (address and write) */
		switch (cc->bus) {
		case CC_BUS_ADDRESS:
			if (!pale) {
				cc->shift = (uint8_t)(cc->shift << 1 | pdata);
				cc->nbits++;
			}
			break;
		case CC_BUS_WRITE:
			cc->shift = (uint8_t)(cc->shift << 1 | pdata);
			if (++cc->nbits == 8) {
				cc->bus = CC_BUS_IDLE;
				write_register(cc, cc->addr, cc->shift, now);
			}
			break;
		case CC_BUS_READ:
			if (++cc->nbits == 8) {
				cc->bus = CC_BUS_IDLE;
				drive_pdata(cc, -1);
			}
			break;
		}
	} else if (cc->bus == CC_BUS_READ) {
		/* falling edge in a read: the chip puts out the next bit */
		drive_pdata(cc, (cc->read_value >> (7 - cc->nbits)) & 1);
	}
}

void cc_finish(struct cc1000 *cc, uint64_t now)
{
	if (cc->stopped)
		return;
	account(cc, now);
	cc->stopped = 1;
}

void cc_mcu_reset(struct cc1000 *cc)
{
	if (cc->bus == CC_BUS_READ)
		drive_pdata(cc, -1);
	cc->bus = CC_BUS_IDLE;
	cc->nbits = 0;
	cc->shift = 0;
	cc->pins = 0;	/* PORTD after the reset */
}

void cc_power_loss(struct cc1000 *cc, uint64_t now)
{
	int old = cc->mode;
	if (cc->stopped)
		return;
	account(cc, now);
	cc_mcu_reset(cc);
	memset(cc->reg, 0, sizeof(cc->reg));
	cc->reg[CC_MAIN] = MAIN_AT_POWER_ON;
	cc->calibrating = 0;
	cc->calibrated[0] = cc->calibrated[1] = 0;
	cc->mode = cc_mode_of(cc->reg[CC_MAIN]);
	cc->pa_since = now;
	if (cc->mode != old && cc->hooks.mode_changed)
		cc->hooks.mode_changed(cc->hooks.ctx, old, cc->mode, now);
	update_lock(cc);
	if (cc->hooks.config_changed)
		cc->hooks.config_changed(cc->hooks.ctx, CC_MAIN, now);
}
