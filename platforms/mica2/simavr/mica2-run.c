/*
 * mica2-run: runs a Mica2 firmware image (an ATmega128 ELF, e.g.
 * build/mica2/main.exe) on simavr and reports what the mote did: the bytes
 * it wrote to UART0 and every change of the LED pins PA2, PA1, PA0
 * (Led0, Led1, Led2; active low), each with the CPU cycle it happened at.
 * With --uart-input, the bytes of a file arrive on UART0's receiver, one per
 * byte time at 57600 baud, as a PC would send them through the MIB510.
 *
 * It runs a given number of cycles, or until the firmware sleeps with
 * interrupts disabled (a test firmware's way to halt) or crashes. Output
 * lines all have the form `name: value`:
 *
 *   led: CYCLE INDEX on|off     a LED pin changed (on = pin low)
 *   uart: [CYCLE ]HEX           a byte written to UART0 (with --uart)
 *   ...then the report: firmware, mcu, frequency, cycles, stop, uart_bytes,
 *   [uart_input_bytes,] led_changes, and the CPU cycles active and in each
 *   sleep mode (cpu_active_cycles, cpu_idle_cycles, cpu_power_save_cycles...).
 *
 * Sleeping is simulated as fast as possible (simavr's default sleeps in
 * real time). Timer0 in asynchronous mode needs nothing here: Debian's
 * simavr 1.6 clocks it from a virtual 32768 Hz source once the firmware sets
 * ASSR.AS0, to the cycle (7372800 / 32768 = 225 cycles per tick exactly).
 * Its update-busy flags in ASSR are not modelled and read as 0.
 */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>

#include "harness.h"
#include "mica2_mcu.h"

#define DEFAULT_MCU "atmega128"
#define DEFAULT_HZ 7372800UL
#define DEFAULT_SECONDS 10
#define MICA2_BAUD 57600UL
#define UART_FRAME_BITS 10	/* start, 8 data, stop */

enum { EXIT_USAGE = 2 };

static const char *prog = "mica2-run";

/* Where each LED sits on port A (Led0 = red PA2, Led1 = green PA1, Led2 = yellow PA0). */
static const int led_bit[3] = { 2, 1, 0 };

static struct {
	avr_t *avr;
	FILE *uart_text;	/* hex lines, or NULL */
	FILE *uart_raw;		/* raw bytes, or NULL */
	int uart_cycles;	/* put the cycle on each uart line */
	FILE *leds;		/* led lines, or NULL */
	uint64_t uart_bytes;
	uint64_t led_changes;
	uint8_t porta;		/* last PORTA value seen */
	uint8_t *input;		/* bytes for UART0's receiver */
	size_t input_len, input_pos;
	avr_cycle_count_t byte_cycles;
	avr_irq_t *uart_rx;
	uint64_t sleep_cycles[MICA2_SLEEP_MODES];
} run;

static void usage_error(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	harness_vdie(prog, EXIT_USAGE, 1, fmt, ap);
}

static void fail(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	harness_vdie(prog, 1, 0, fmt, ap);
}

static void help(void)
{
	printf("usage: %s [options] FIRMWARE.elf\n"
	       "Runs a Mica2 firmware on simavr (%s at %lu Hz) and reports its UART0 output\n"
	       "and LED changes as `name: value` lines.\n"
	       "  -c, --cycles N      run at most N CPU cycles (default: %d s worth)\n"
	       "  -u, --uart FILE     write each UART0 byte as a `uart: HEX` line to FILE ('-': stdout)\n"
	       "  -r, --uart-raw FILE write the UART0 bytes unchanged to FILE\n"
	       "  -t, --uart-cycles   put the CPU cycle on each uart line: `uart: CYCLE HEX`\n"
	       "  -i, --uart-input FILE  feed FILE's bytes to UART0's receiver at 57600 baud\n"
	       "  -a, --uart-input-at N  ...starting at cycle N (default: 0.1 s worth)\n"
	       "  -l, --leds FILE     write LED changes to FILE instead of stdout ('-': stdout)\n"
	       "  -L, --no-leds       do not list LED changes (they are still counted)\n"
	       "  -m, --mcu NAME      simavr core (default %s)\n"
	       "  -f, --frequency HZ  CPU clock (default %lu)\n"
	       "  -h, --help          this text\n"
	       "Stops early when the firmware sleeps with interrupts off (stop: halted) or\n"
	       "crashes (stop: crashed, exit status 1). Usage errors exit with status 2.\n",
	       prog, DEFAULT_MCU, DEFAULT_HZ, DEFAULT_SECONDS, DEFAULT_MCU, DEFAULT_HZ);
}

static uint64_t parse_count(const char *text, const char *what)
{
	char *end;
	unsigned long long v;
	if (!*text || *text == '-')
		usage_error("%s must be a positive number, not '%s'", what, text);
	errno = 0;
	v = strtoull(text, &end, 0);
	if (errno || *end || v == 0)
		usage_error("%s must be a positive number, not '%s'", what, text);
	return v;
}

static FILE *open_out(const char *path, const char *mode)
{
	FILE *f;
	if (strcmp(path, "-") == 0)
		return stdout;
	f = fopen(path, mode);
	if (!f)
		fail("cannot write %s: %s", path, strerror(errno));
	return f;
}

/* simavr's own messages: errors only, on stderr, so stdout stays ours; and
 * none while setting up, where this program says what went wrong itself. */
static int simavr_errors_shown;

static void quiet_logger(avr_t *avr, const int level, const char *fmt, va_list ap)
{
	(void)avr;
	if (simavr_errors_shown && level <= LOG_ERROR)
		vfprintf(stderr, fmt, ap);
}

/* elf_read_firmware takes almost any file; an ELF for AVR (machine 83) it
 * must be. */
static void check_elf(const char *path)
{
	unsigned char header[20];
	size_t n;
	FILE *f = fopen(path, "rb");
	if (!f)
		fail("cannot read %s: %s", path, strerror(errno));
	n = fread(header, 1, sizeof(header), f);
	fclose(f);
	if (n < sizeof(header) || memcmp(header, "\177ELF", 4) != 0)
		fail("%s is not an ELF image", path);
	if (header[18] != 83 || header[19] != 0)
		fail("%s is an ELF image, but not for the AVR", path);
}

/* A cycle timer at the limit, so that a sleeping firmware wakes there
 * instead of sleeping past it. */
static avr_cycle_count_t at_limit(avr_t *avr, avr_cycle_count_t when, void *param)
{
	(void)avr;
	(void)when;
	(void)param;
	return 0;
}

/* Simulated sleep takes no real time; it is counted by sleep mode. simavr
 * advances the clock by 1 + how_long cycles for each call. */
static void on_sleep(avr_t *avr, avr_cycle_count_t how_long)
{
	run.sleep_cycles[mica2_sleep_mode(avr)] += 1 + how_long;
}

static void read_input(const char *path)
{
	FILE *f = fopen(path, "rb");
	size_t cap = 4096;
	if (!f)
		fail("cannot read %s: %s", path, strerror(errno));
	run.input = malloc(cap);
	for (;;) {
		size_t n;
		if (run.input_len == cap)
			run.input = realloc(run.input, cap *= 2);
		if (!run.input)
			fail("out of memory");
		n = fread(run.input + run.input_len, 1, cap - run.input_len, f);
		if (n == 0)
			break;
		run.input_len += n;
	}
	fclose(f);
}

/* One input byte per byte time; simavr's UART queues it and raises the
 * receive interrupt, if the firmware has the receiver on. */
static avr_cycle_count_t feed_input(avr_t *avr, avr_cycle_count_t when, void *param)
{
	(void)avr;
	(void)param;
	if (run.input_pos >= run.input_len)
		return 0;
	avr_raise_irq(run.uart_rx, run.input[run.input_pos++]);
	return run.input_pos < run.input_len ? when + run.byte_cycles : 0;
}

static void uart_out(struct avr_irq_t *irq, uint32_t value, void *param)
{
	uint8_t b = (uint8_t)value;
	(void)irq;
	(void)param;
	run.uart_bytes++;
	if (run.uart_raw)
		fputc(b, run.uart_raw);
	if (run.uart_text) {
		if (run.uart_cycles)
			fprintf(run.uart_text, "uart: %" PRIu64 " %02x\n", (uint64_t)run.avr->cycle, b);
		else
			fprintf(run.uart_text, "uart: %02x\n", b);
	}
}

static void porta_written(struct avr_irq_t *irq, uint32_t value, void *param)
{
	uint8_t now = (uint8_t)value, changed = now ^ run.porta;
	int led;
	(void)irq;
	(void)param;
	run.porta = now;
	for (led = 0; led < 3; led++) {
		if (!(changed & (1 << led_bit[led])))
			continue;
		run.led_changes++;
		if (run.leds)
			fprintf(run.leds, "led: %" PRIu64 " %d %s\n", (uint64_t)run.avr->cycle, led,
				(now >> led_bit[led]) & 1 ? "off" : "on");
	}
}

int main(int argc, char **argv)
{
	static const struct option options[] = {
		{ "cycles", required_argument, NULL, 'c' },
		{ "uart", required_argument, NULL, 'u' },
		{ "uart-raw", required_argument, NULL, 'r' },
		{ "uart-cycles", no_argument, NULL, 't' },
		{ "uart-input", required_argument, NULL, 'i' },
		{ "uart-input-at", required_argument, NULL, 'a' },
		{ "leds", required_argument, NULL, 'l' },
		{ "no-leds", no_argument, NULL, 'L' },
		{ "mcu", required_argument, NULL, 'm' },
		{ "frequency", required_argument, NULL, 'f' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *mcu = DEFAULT_MCU, *firmware_path;
	uint64_t frequency = DEFAULT_HZ, limit = 0, input_at = 0;
	const char *input_path = NULL;
	int opt, no_leds = 0, state;
	const char *stop;
	elf_firmware_t firmware;
	uint32_t uart_flags = 0;
	avr_t *avr;

	run.leds = stdout;
	opterr = 0;
	while ((opt = getopt_long(argc, argv, ":c:u:r:ti:a:l:Lm:f:h", options, NULL)) != -1) {
		switch (opt) {
		case 'c': limit = parse_count(optarg, "--cycles"); break;
		case 'u': run.uart_text = open_out(optarg, "w"); break;
		case 'r':
			if (strcmp(optarg, "-") == 0)
				usage_error("--uart-raw needs a file, not stdout");
			run.uart_raw = open_out(optarg, "wb");
			break;
		case 't': run.uart_cycles = 1; break;
		case 'i': input_path = optarg; break;
		case 'a': input_at = parse_count(optarg, "--uart-input-at"); break;
		case 'l': run.leds = open_out(optarg, "w"); break;
		case 'L': no_leds = 1; break;
		case 'm': mcu = optarg; break;
		case 'f': frequency = parse_count(optarg, "--frequency"); break;
		case 'h': help(); return 0;
		case ':': usage_error("option %s needs a value", argv[optind - 1]); break;
		default: usage_error("unknown option %s", argv[optind - 1]); break;
		}
	}
	if (optind != argc - 1)
		usage_error(optind == argc ? "no firmware given" : "one firmware only");
	if (frequency > UINT32_MAX)
		usage_error("--frequency %" PRIu64 " is too high", frequency);
	if (no_leds)
		run.leds = NULL;
	firmware_path = argv[optind];
	if (limit == 0)
		limit = frequency * DEFAULT_SECONDS;
	if (input_at && !input_path)
		usage_error("--uart-input-at goes with --uart-input");
	if (input_at == 0)
		input_at = frequency / 10;

	avr_global_logger_set(quiet_logger);
	memset(&firmware, 0, sizeof(firmware));
	check_elf(firmware_path);
	if (elf_read_firmware(firmware_path, &firmware) != 0 || firmware.flashsize == 0)
		fail("%s has no program for the AVR", firmware_path);

	avr = avr_make_mcu_by_name(mcu);
	if (!avr)
		usage_error("simavr has no core '%s'", mcu);
	run.avr = avr;
	avr_init(avr);
	avr->log = LOG_ERROR;
	avr_load_firmware(avr, &firmware);
	/* The image carries no .mmcu section: the clock is ours to give. */
	avr->frequency = (uint32_t)frequency;
	avr->sleep = on_sleep;
	mica2_reset_as_the_chip(avr);

	/* UART0: no console echo, and no real-time pause when the firmware
	 * polls the status register. */
	avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &uart_flags);
	avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
				uart_out, NULL);
	avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('A'), IOPORT_IRQ_REG_PORT),
				porta_written, NULL);
	if (input_path) {
		read_input(input_path);
		run.uart_rx = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
		run.byte_cycles = frequency * UART_FRAME_BITS / MICA2_BAUD;
		if (run.input_len)
			avr_cycle_timer_register(avr, input_at, feed_input, NULL);
	}

	avr_cycle_timer_register(avr, limit, at_limit, NULL);
	simavr_errors_shown = 1;
	state = cpu_Running;
	while (avr->cycle < limit) {
		state = avr_run(avr);
		if (state == cpu_Done || state == cpu_Crashed)
			break;
	}

	if (state == cpu_Crashed)
		stop = "crashed";
	else if (state == cpu_Done)
		stop = "halted";
	else
		stop = "limit";
	if (run.uart_text)
		fflush(run.uart_text);
	if (run.uart_raw && run.uart_raw != stdout)
		fclose(run.uart_raw);
	if (run.leds && run.leds != stdout)
		fclose(run.leds);
	printf("firmware: %s\n", firmware_path);
	printf("mcu: %s\n", mcu);
	printf("frequency: %" PRIu64 "\n", frequency);
	printf("cycles: %" PRIu64 "\n", (uint64_t)avr->cycle);
	printf("stop: %s\n", stop);
	printf("uart_bytes: %" PRIu64 "\n", run.uart_bytes);
	if (input_path)
		printf("uart_input_bytes: %zu\n", run.input_pos);
	printf("led_changes: %" PRIu64 "\n", run.led_changes);
	{
		uint64_t asleep = 0;
		for (int i = 0; i < MICA2_SLEEP_MODES; i++)
			asleep += run.sleep_cycles[i];
		if (asleep > avr->cycle)
			asleep = avr->cycle;
		printf("cpu_active_cycles: %" PRIu64 "\n", (uint64_t)avr->cycle - asleep);
		for (int i = 0; i < MICA2_SLEEP_MODES; i++)
			if (run.sleep_cycles[i] || (i != 4 && i != 5))
				printf("cpu_%s_cycles: %" PRIu64 "\n", mica2_sleep_names[i], run.sleep_cycles[i]);
	}
	fflush(stdout);
	avr_terminate(avr);
	return state == cpu_Crashed ? 1 : 0;
}
