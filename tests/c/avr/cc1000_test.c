/*
 * cc1000_test: a bare-C Mica2 firmware that drives the CC1000 the way the
 * TinyOS stack does, through the pins only, for the tests of mica2-net.
 *
 * Every role boots the same way: UART0 at 57600 8N1 (U2X, UBRR0 15; sent
 * from a ring by the UDRE interrupt, so the CPU sleeps meanwhile), the
 * radio configured over the bit-banged bus (PALE PD4, PCLK PD6, PDATA PD7),
 * calibrated for RX and TX (CAL_START, polling CAL_COMPLETE, CHP_OUT on
 * PA6), then left listening in RX; and it reports each step as a text line
 * on UART0:
 *
 *   id=ID am=ADDR                      TOS_NODE_ID, ActiveMessageAddressC__addr
 *   lock0=L                            CHP_OUT in RX before calibrating
 *   cal rx=CAL polls=N lock=L          CAL read back, reads polled, CHP_OUT
 *   cal tx=CAL polls=N lock=L
 *   regs main=.. freq2a=.. pll=.. modem0=..   read back over the bus
 *   rssi=R                             ADC0 (REFS = 0) in RX, nobody sending
 *
 * ROLE_TX (-DROLE_TX): counts TX_PERIOD_BYTES byte interrupts in RX, waits a
 *   pseudo-random 0..3068 cycles (so frames start at any bit offset of a
 *   receiver's byte clock; the generator is seeded from the RSSI noise and
 *   the node id), enters TX and sends through the SPI interrupt a preamble
 *   of PREAMBLE bytes 0xAA, the sync word 0x33 0xCC, the header (dest 0xFFFF,
 *   src TOS_NODE_ID, length 4, group 0x22, type 6), the payload (sequence
 *   number, big-endian, then 0x7E 0x5A), the CRC-16 (0x1021, init 0, low byte
 *   first) and 3 flush bytes; then back to RX. Its SPI interrupt reads SPDR
 *   again after writing the next byte, and counts the times that second read
 *   differs from the first. `tx seq=N spi_rereads_differ=K` per frame; at
 *   most TX_FRAMES frames (0: no limit). With -DTX_MIXED (role "mixed") the
 *   frames cycle through a RadioCounter frame (length 2, type 6, the sequence
 *   number), the same with a broken CRC, and one whose length byte is 200.
 * ROLE_RX (-DROLE_RX): inverts every received byte, counts preamble bytes,
 *   searches the sync word at any bit offset, de-shifts the frame, checks
 *   its CRC and writes
 *     rx src=S dest=D len=L type=T seq=N off=O crc=ok|bad rssi=R raw=XXXXXX
 *   where raw is the three bytes, as SPDR gave them (not inverted), in which
 *   it found the sync word starting O bits into the first.
 * ROLE_CRASH: after booting, jumps to an address past the program.
 * -DMODEM0_VALUE=V writes V to MODEM0 instead of 0x55.
 * ROLE_STACK: after booting, recurses until the stack runs into .bss.
 * ROLE_ISRSTACK: a receiver whose SPI interrupt, at its 50th byte, calls a
 *   function whose frame takes the stack 16 bytes below the end of .bss
 *   (_end) and writes only the frame's top byte, then returns: a brief
 *   overflow, over before the interrupt ends, that leaves the RAM just
 *   above .bss untouched.
 * ROLE_OVERRUN: a receiver that, after booting, writes the byte just above
 *   the end of its static data (_end), as a write past the end of an array
 *   in .bss would.
 * ROLE_NOINIT: a receiver with 64 bytes in .noinit (after .bss, before _end),
 *   written at boot.
 * ROLE_JAM: tuned to TinyOS's 914.077 MHz preset instead; after booting it
 *   enters TX and stays there with its SPI off: a carrier on another band,
 *   with no data, for as long as it runs.
 */
#include <stdint.h>
#include <avr/io.h>
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include <util/delay.h>
#include <util/delay_basic.h>

#ifndef TX_PERIOD_BYTES
#define TX_PERIOD_BYTES 100
#endif
#ifndef TX_FRAMES
#define TX_FRAMES 0
#endif
#ifndef PREAMBLE
#define PREAMBLE 6
#endif
#ifndef MODEM0_VALUE
#define MODEM0_VALUE 0x55		/* 19.2 kbit/s Manchester, 14.7456 MHz */
#endif

/* Patched by the installer (or mica2-net) in .data's flash image. */
volatile uint16_t TOS_NODE_ID = 1;
volatile uint16_t ActiveMessageAddressC__addr = 1;

/* CC1000 registers */
enum {
	MAIN = 0x00, FREQ_2A = 0x01, CURRENT = 0x09, FRONT_END = 0x0A, PA_POW = 0x0B, PLL = 0x0C,
	LOCK = 0x0D, CAL = 0x0E, MODEM2 = 0x0F, MODEM1 = 0x10, MODEM0 = 0x11, MATCH = 0x12,
	FSCTRL = 0x13, TEST4 = 0x42,
};

#define PALE PD4
#define PCLK PD6
#define PDATA PD7
#define CHP_OUT PA6

/* ---- UART0 ---- */

/* Interrupt-driven, as TinyOS's UART stack: a ring the UDRE interrupt
 * drains, so the CPU sleeps while a report goes out. */
#define RING 128
static volatile uint8_t ring[RING];
static volatile uint8_t ring_head, ring_tail;

ISR(USART0_UDRE_vect)
{
	if (ring_head != ring_tail) {
		UDR0 = ring[ring_tail];
		ring_tail = (ring_tail + 1) & (RING - 1);
	} else {
		UCSR0B &= ~_BV(UDRIE0);
	}
}

static void uart_init(void)
{
	UBRR0H = 0;
	UBRR0L = 15;
	UCSR0A = _BV(U2X0);
	UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
	UCSR0B = _BV(TXEN0);
}

/* Needs interrupts on. */
static void put(char c)
{
	uint8_t next = (ring_head + 1) & (RING - 1);
	while (next == ring_tail)
		;
	ring[ring_head] = (uint8_t)c;
	ring_head = next;
	UCSR0B |= _BV(UDRIE0);
}

static void __attribute__((unused)) uart_flush(void)
{
	while (ring_head != ring_tail)
		;
	_delay_ms(1);
}

static void puts_(const char *s)
{
	while (*s)
		put(*s++);
}

static void put_dec(uint16_t v)
{
	char buf[6];
	uint8_t n = 0;
	do {
		buf[n++] = '0' + v % 10;
		v /= 10;
	} while (v);
	while (n)
		put(buf[--n]);
}

static void put_hex(uint8_t v)
{
	static const char digits[] = "0123456789abcdef";
	put(digits[v >> 4]);
	put(digits[v & 15]);
}

static void field_dec(const char *name, uint16_t v)
{
	puts_(name);
	put_dec(v);
}

static void field_hex(const char *name, uint8_t v)
{
	puts_(name);
	put_hex(v);
}

/* ---- the CC1000 configuration bus ---- */

static void bus_bit(uint8_t bit)
{
	if (bit)
		PORTD |= _BV(PDATA);
	else
		PORTD &= ~_BV(PDATA);
	PORTD &= ~_BV(PCLK);
	PORTD |= _BV(PCLK);
}

static void bus_address(uint8_t addr, uint8_t write)
{
	PORTD &= ~_BV(PALE);
	for (int8_t i = 6; i >= 0; i--)
		bus_bit((addr >> i) & 1);
	bus_bit(write);
}

static void cc_write(uint8_t addr, uint8_t v)
{
	uint8_t s = SREG;
	cli();
	bus_address(addr, 1);
	PORTD |= _BV(PALE);
	for (int8_t i = 7; i >= 0; i--)
		bus_bit((v >> i) & 1);
	PORTD |= _BV(PDATA);
	SREG = s;
}

static uint8_t cc_read(uint8_t addr)
{
	uint8_t v = 0, s = SREG;
	cli();
	bus_address(addr, 0);
	DDRD &= ~_BV(PDATA);
	PORTD |= _BV(PDATA);		/* pull-up on: the chip must still win */
	PORTD |= _BV(PALE);
	for (uint8_t i = 0; i < 8; i++) {
		PORTD &= ~_BV(PCLK);
		v = (uint8_t)(v << 1 | ((PIND >> PDATA) & 1));
		PORTD |= _BV(PCLK);
	}
	DDRD |= _BV(PDATA);
	PORTD |= _BV(PDATA);
	SREG = s;
	return v;
}

static uint8_t lock_pin(void)
{
	return (PINA >> CHP_OUT) & 1;
}

static uint16_t calibrate(void)
{
	uint16_t polls = 0;
	cc_write(CAL, 0xA6);		/* CAL_START | CAL_WAIT | 6 */
	do
		polls++;
	while (!(cc_read(CAL) & 0x08) && polls < 60000);
	cc_write(CAL, 0x26);
	return polls;
}

static uint16_t rssi(void)
{
	uint16_t v;
	ADMUX = 0;			/* REFS = 0 (AREF), ADC0 */
	ADCSRA = _BV(ADEN) | _BV(ADSC) | _BV(ADPS2) | _BV(ADPS1);
	while (ADCSRA & _BV(ADSC))
		;
	v = ADCL;
	v |= (uint16_t)ADCH << 8;
	return v;
}

static void rx_mode(void)
{
	cc_write(CURRENT, 0x44);
	cc_write(PA_POW, 0x00);
	cc_write(MAIN, 0x11);
	_delay_us(125);
}

static void radio_init(void)
{
#if defined(ROLE_JAM)
	static const uint8_t preset[12] = {	/* 0x01..0x0C: 914.077 MHz */
		0x5C, 0xE0, 0x00, 0x5C, 0xDB, 0x42, 0x01, 0xAA, 0x8C, 0x32, 0x80, 0x30,
	};
#else
	static const uint8_t preset[12] = {	/* 0x01..0x0C: 434.845 MHz */
		0x51, 0x00, 0x00, 0x50, 0xF7, 0x4F, 0x03, 0x0E, 0x44, 0x02, 0x0F, 0x58,
	};
#endif
	uint16_t polls;

	DDRD |= _BV(PALE) | _BV(PCLK) | _BV(PDATA);
	PORTD |= _BV(PALE) | _BV(PCLK) | _BV(PDATA);
	DDRA &= ~_BV(CHP_OUT);

	cc_write(MAIN, 0x3A);		/* reset, crystal on */
	cc_write(MAIN, 0x3B);		/* core on */
	_delay_ms(2);
	cc_write(PA_POW, 0x80);
	cc_write(MODEM2, 0x00);
	cc_write(MODEM1, 0x6F);
	cc_write(MODEM0, MODEM0_VALUE);
	cc_write(FSCTRL, 0x01);
	for (uint8_t i = 0; i < sizeof(preset); i++)
		cc_write(FREQ_2A + i, preset[i]);
	cc_write(MATCH, 0x70);

	cc_write(PA_POW, 0x00);
	cc_write(TEST4, 0x3F);
	cc_write(MAIN, 0x11);		/* RX, register set A */
	field_dec("lock0=", lock_pin());
	put('\n');
	polls = calibrate();
	field_hex("cal rx=", cc_read(CAL));
	field_dec(" polls=", polls);
	field_dec(" lock=", lock_pin());
	put('\n');
	cc_write(MAIN, 0xE1);		/* TX, register set B */
	cc_write(CURRENT, 0x81);
	cc_write(PA_POW, 0x00);
	polls = calibrate();
	field_hex("cal tx=", cc_read(CAL));
	field_dec(" polls=", polls);
	field_dec(" lock=", lock_pin());
	put('\n');
	rx_mode();
	field_hex("regs main=", cc_read(MAIN));
	field_hex(" freq2a=", cc_read(FREQ_2A));
	field_hex(" pll=", cc_read(PLL));
	field_hex(" modem0=", cc_read(MODEM0));
	put('\n');
}

/* ---- the data path (SPI slave, one interrupt per radio byte) ---- */

enum { M_RX, M_TX_START, M_TX, M_TX_DONE };
static volatile uint8_t mode = M_RX;
static volatile uint16_t rx_bytes;
static volatile uint8_t wake;

static uint8_t tx_buf[PREAMBLE + 2 + 7 + 4 + 2 + 3];
static volatile uint8_t tx_idx;
static volatile uint16_t spi_rereads_differ;

/* receiver */
enum { R_LISTEN, R_SYNC, R_DATA };
static uint8_t r_state, r_pre, r_sync_bytes, r_offset, r_prev, r_n, r_len;
static uint32_t r_w, r_raw;
static uint32_t report_raw, r_sync_raw;
static uint8_t r_pkt[7 + 28 + 2];
static volatile uint8_t report_full;
static uint8_t report[7 + 28 + 2], report_n, report_offset;
static uint16_t report_rssi;
static uint8_t rssi_pending;
static uint16_t r_rssi;

static void adc_start(void)
{
	ADMUX = 0;
	ADCSRA = _BV(ADEN) | _BV(ADSC) | _BV(ADPS2) | _BV(ADPS1);
}

static void receive(uint8_t b)
{
	if (rssi_pending && !(ADCSRA & _BV(ADSC))) {
		r_rssi = ADCL;
		r_rssi |= (uint16_t)ADCH << 8;
		rssi_pending = 0;
	}
	switch (r_state) {
	case R_LISTEN:
		if (b == 0xAA || b == 0x55) {
			if (++r_pre > 2) {
				r_state = R_SYNC;
				r_sync_bytes = 0;
				r_w = b;
				r_raw = (uint8_t)~b;
			}
		} else {
			r_pre = 0;
		}
		break;
	case R_SYNC:
		r_w = r_w << 8 | b;
		r_raw = r_raw << 8 | (uint8_t)~b;
		for (uint8_t o = 0; o < 8; o++) {
			if ((uint16_t)(r_w >> (8 - o)) == 0x33CC) {
				r_state = R_DATA;
				r_offset = o;
				r_sync_raw = r_raw & 0xFFFFFF;
				r_prev = b;
				r_n = 0;
				adc_start();
				rssi_pending = 1;
				return;
			}
		}
		if (++r_sync_bytes > 8) {
			r_state = R_LISTEN;
			r_pre = 0;
		}
		break;
	default: {
		uint8_t d = (uint8_t)((((uint16_t)r_prev << 8) | b) >> (8 - r_offset));
		r_prev = b;
		r_pkt[r_n++] = d;
		if (r_n == 5) {
			r_len = d;
			if (r_len > 28) {
				r_state = R_LISTEN;
				r_pre = 0;
				break;
			}
		}
		if (r_n >= 7 && r_n == 7 + r_len + 2) {
			if (!report_full) {
				for (uint8_t i = 0; i < r_n; i++)
					report[i] = r_pkt[i];
				report_n = r_n;
				report_offset = r_offset;
				report_rssi = r_rssi;
				report_raw = r_sync_raw;
				report_full = 1;
				wake = 1;
			}
			r_state = R_LISTEN;
			r_pre = 0;
		}
		break;
	}
	}
}

#if defined(ROLE_ISRSTACK)
extern uint8_t _end;
volatile uint8_t deep_sink;
static uint16_t isr_bytes;

static void __attribute__((noinline)) deep(void)
{
	uint16_t n = SP - (uint16_t)&_end + 16;
	volatile uint8_t frame[n];
	frame[n - 1] = 1;
	deep_sink = frame[n - 1];
}
#endif

#if defined(ROLE_NOINIT)
static volatile uint8_t kept[64] __attribute__((section(".noinit")));
#endif

ISR(SPI_STC_vect)
{
	uint8_t raw = SPDR;
	switch (mode) {
	case M_TX:
		if (tx_idx < sizeof(tx_buf)) {
			SPDR = tx_buf[tx_idx++];
			/* SPDR reads the byte received, however often, and reading
			 * it does not change the byte to send. */
			if (SPDR != raw)
				spi_rereads_differ++;
		} else {
			mode = M_TX_DONE;
			wake = 1;
		}
		break;
	case M_RX:
		rx_bytes++;
#if defined(ROLE_ISRSTACK)
		if (++isr_bytes == 50)
			deep();
#endif
		if (rx_bytes >= TX_PERIOD_BYTES)
			wake = 1;
		receive((uint8_t)~raw);
		break;
	default:
		break;
	}
}

static void spi_listen(void)
{
	DDRB &= ~(_BV(PB0) | _BV(PB2) | _BV(PB3));
	SPCR = _BV(SPIE) | _BV(SPE);	/* slave, mode 0: 0xC0 */
}

static uint16_t crc_byte(uint16_t crc, uint8_t v)
{
	crc ^= (uint16_t)v << 8;
	for (uint8_t i = 0; i < 8; i++)
		crc = (crc & 0x8000) ? (uint16_t)(crc << 1 ^ 0x1021) : (uint16_t)(crc << 1);
	return crc;
}

static void wait_for_work(void)
{
	set_sleep_mode(SLEEP_MODE_IDLE);
	cli();
	if (!wake) {
		sleep_enable();
		sei();
		sleep_cpu();
		sleep_disable();
	}
	sei();
	wake = 0;
}

static void print_report(void)
{
	uint16_t crc = 0;
	uint8_t len = report[4];
	for (uint8_t i = 0; i < 7 + len; i++)
		crc = crc_byte(crc, report[i]);
	field_dec("rx src=", (uint16_t)report[2] << 8 | report[3]);
	field_dec(" dest=", (uint16_t)report[0] << 8 | report[1]);
	field_dec(" len=", len);
	field_dec(" type=", report[6]);
	field_dec(" seq=", len >= 2 ? (uint16_t)report[7] << 8 | report[8] : 0);
	field_dec(" off=", report_offset);
	puts_(crc == (uint16_t)(report[7 + len] | report[8 + len] << 8) ? " crc=ok" : " crc=bad");
	field_dec(" rssi=", report_rssi);
	field_hex(" raw=", (uint8_t)(report_raw >> 16));
	put_hex((uint8_t)(report_raw >> 8));
	put_hex((uint8_t)report_raw);
	put('\n');
}

#if defined(ROLE_TX)
static uint8_t frames_done(uint16_t seq)
{
#if TX_FRAMES
	return seq >= TX_FRAMES;
#else
	(void)seq;
	return 0;
#endif
}

static uint16_t lfsr;

static uint16_t next_random(void)
{
	/* 16-bit Galois LFSR, taps 0xB400 */
	lfsr = (lfsr >> 1) ^ (-(lfsr & 1u) & 0xB400u);
	return lfsr;
}

static void send_frame(uint16_t seq)
{
	uint8_t n = 0, h;
	uint16_t crc = 0, src = TOS_NODE_ID;
#if defined(TX_MIXED)
	/* A RadioCounter frame (type 6, a 2-byte counter), then the same with
	 * its CRC broken, then one whose length byte says 200 (the MTU is 28). */
	uint8_t kind = seq % 3;
	uint8_t body[7 + 2] = {
		0xFF, 0xFF, (uint8_t)(src >> 8), (uint8_t)src, kind == 2 ? 200 : 2, 0x22, 6,
		(uint8_t)(seq >> 8), (uint8_t)seq,
	};
#else
	uint8_t body[7 + 4] = {
		0xFF, 0xFF, (uint8_t)(src >> 8), (uint8_t)src, 4, 0x22, 6,
		(uint8_t)(seq >> 8), (uint8_t)seq, 0x7E, 0x5A,
	};
#endif
	for (h = 0; h < PREAMBLE; h++)
		tx_buf[n++] = 0xAA;
	tx_buf[n++] = 0x33;
	tx_buf[n++] = 0xCC;
	for (h = 0; h < sizeof(body); h++) {
		tx_buf[n++] = body[h];
		crc = crc_byte(crc, body[h]);
	}
#if defined(TX_MIXED)
	if (kind == 1)
		crc ^= 0x0100;
#endif
	tx_buf[n++] = (uint8_t)crc;
	tx_buf[n++] = (uint8_t)(crc >> 8);
	while (n < sizeof(tx_buf))
		tx_buf[n++] = 0xAA;

	_delay_loop_2(next_random() % 768);	/* 0..3068 cycles */
	mode = M_TX_START;
	cc_write(MAIN, 0xE1);
	cc_write(CURRENT, 0x81);
	_delay_us(250);
	cc_write(PA_POW, 0x0F);
	_delay_us(20);
	DDRB |= _BV(PB3);
	tx_idx = 1;
	SPDR = tx_buf[0];
	mode = M_TX;
}
#endif

int main(void)
{
	uint16_t noise;

	uart_init();
	sei();
	field_dec("id=", TOS_NODE_ID);
	field_dec(" am=", ActiveMessageAddressC__addr);
	put('\n');
	radio_init();
	noise = rssi();
	field_dec("rssi=", noise);
	put('\n');
#if defined(ROLE_TX)
	lfsr = (uint16_t)(noise * 40503u) ^ (uint16_t)(TOS_NODE_ID * 2654u) ^ 0xACE1u;
	if (!lfsr)
		lfsr = 1;
#endif

#if defined(ROLE_CRASH)
	uart_flush();
	cli();
	((void (*)(void))0xF000)();	/* word address 0xF000: byte 0x1E000, erased flash */
#elif defined(ROLE_STACK)
	{
		extern void recurse(uint16_t depth);
		uart_flush();
		recurse(0);
	}
#elif defined(ROLE_OVERRUN)
	{
		extern uint8_t _end;
		*(volatile uint8_t *)&_end = 0;
	}
#elif defined(ROLE_NOINIT)
	for (uint8_t i = 0; i < sizeof(kept); i++)
		kept[i] = i;
#elif defined(ROLE_JAM)
	cc_write(MAIN, 0xE1);		/* TX, register set B */
	cc_write(CURRENT, 0xF3);
	_delay_us(250);
	cc_write(PA_POW, 0x80);
	for (;;) {
		set_sleep_mode(SLEEP_MODE_IDLE);
		sleep_mode();
	}
#endif

	spi_listen();
#if defined(ROLE_TX)
	uint16_t seq = 0;
#endif
	for (;;) {
		wait_for_work();
		if (report_full) {
			print_report();
			report_full = 0;
		}
#if defined(ROLE_TX)
		if (mode == M_TX_DONE) {
			rx_mode();
			mode = M_RX;
			rx_bytes = 0;
			field_dec("tx seq=", seq);
			field_dec(" spi_rereads_differ=", spi_rereads_differ);
			put('\n');
			seq++;
		} else if (mode == M_RX && rx_bytes >= TX_PERIOD_BYTES && !frames_done(seq)) {
			send_frame(seq);
		}
#else
		rx_bytes = 0;
#endif
	}
}

#if defined(ROLE_STACK)
volatile uint8_t sink;

void recurse(uint16_t depth)
{
	volatile uint8_t pad[8];
	pad[0] = (uint8_t)depth;
	_delay_us(100);
	recurse(depth + 1);
	sink = pad[0];
}
#endif
