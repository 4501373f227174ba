/*
 * channel: the air between simulated Mica2 radios, bit by bit.
 *
 * A transmitter's byte captured at its byte tick k is on the air during
 * [k, k + 3072) cycles, bit i (MSB first) during [k + 384 i, k + 384 (i + 1)).
 * A receiver's byte delivered at its tick T is made of the 8 bits it samples
 * at the centres of its own bit slots over [T - 2 * 3072, T - 3072): one byte
 * of demodulator latency, so that the harness, advancing every mote by at
 * most one byte time per step, always knows every transmitter's bits by
 * then. A transmitter is heard at a sample when it is in TX on the
 * receiver's frequency, with a link, its burst not lost on that link. A
 * sample is the transmitted bit of the one heard transmitter whose power
 * (the link's gain) is at least the receiver's sensitivity, when it is
 * alone or at least CH_CAPTURE_DB above the sum of the others heard then
 * (capture); a random bit otherwise (nobody, too weak, or a collision). Every linked transmitter's carrier on
 * the receiver's channel (the same 20 kHz match) counts toward its RSSI.
 *
 * The channel also reads the frames the transmitters send (sync word
 * 0x33 0xCC after the preamble, 7-byte header with the length in its 5th
 * byte, payload, CRC-16) and tells, per receiver, which it heard cleanly
 * (every bit from that one transmitter while listening) and why the others
 * were missed.
 */
#ifndef CHANNEL_H
#define CHANNEL_H

#include <stdint.h>
#include <stdio.h>

#define CH_BYTE_CYCLES 3072	/* 8 bits at 19.2 kbit/s, 7372800 Hz */
#define CH_BIT_CYCLES 384
#define CH_NEVER UINT64_MAX
#define CH_SAME_CHANNEL_HZ 20000.0
#define CH_DEFAULT_GAIN_DBM (-60.0)
#define CH_NOISE_FLOOR_DBM (-100.0)
#define CH_NOISE_JITTER_DB 1.0
/* Receiver sensitivity, a hard threshold. The CC1000 datasheet (SWRS048)
 * gives typically -110 dBm at 2.4 kBaud on its first page; its figure for
 * the 38.4 kBaud Manchester (19.2 kbit/s) mode used here was not at hand,
 * and a higher rate needs more signal: assumed -105 dBm. */
#define CH_SENSITIVITY_DBM (-105.0)
/* Capture: the strongest of overlapping transmitters gets its bits through
 * when it is this much above the sum of the others (an assumed margin). */
#define CH_CAPTURE_DB 10.0

struct channel;

struct ch_stats {
	uint64_t tx_bursts, tx_bytes;
	uint64_t frames_sent, frames_sent_bad_crc, frames_truncated, acks_sent;
	uint64_t frames_heard, missed_collision, missed_loss, missed_not_listening;
	uint64_t missed_weak;		/* the link below CH_SENSITIVITY_DBM */
	uint64_t rx_bytes;
};

/* n radios; ids name them in the trace; trace (or NULL) gets a line per TX
 * burst that put bytes on the air: `tx: ID CYCLE HEXBYTES`. */
struct channel *ch_new(int n, const uint16_t *ids, uint64_t seed, FILE *trace);
void ch_free(struct channel *ch);

/* Links: all-to-all at CH_DEFAULT_GAIN_DBM until ch_clear_links. */
void ch_clear_links(struct channel *ch);
void ch_set_gain(struct channel *ch, int src, int dst, double dbm);
int ch_has_link(const struct channel *ch, int src, int dst);
void ch_set_loss(struct channel *ch, int src, int dst, double p);
void ch_set_loss_all(struct channel *ch, double p);

/* Radio m changed mode (cc_mode values) at cycle `at`. */
void ch_mode(struct channel *ch, int m, int old_mode, int new_mode, uint64_t at);
/* Radio m's frequencies in Hz (0: not tuned). */
/* PA_POW became zero (pa_on 0) or not at `at`: a TX mode radiates only with it on. */
void ch_power(struct channel *ch, int m, int pa_on, uint64_t at);
void ch_frequencies(struct channel *ch, int m, double rx_hz, double tx_hz);
/* Radio m's byte tick at cycle T (RX or TX mode). spi_on: the MCU's SPI is
 * enabled, so tx_byte (the byte it last wrote to SPDR) goes on the air in
 * TX. Returns the byte the MCU's SPI receives: in RX the bits heard,
 * inverted as the CC1000's high-side LO delivers them; in TX tx_byte. */
uint8_t ch_tick(struct channel *ch, int m, uint64_t T, int spi_on, uint8_t tx_byte);
/* Power on radio m's channel at its antenna at cycle t, dBm (noise floor
 * included). */
double ch_power_dbm(struct channel *ch, int m, uint64_t t);
/* Every radio has run to at least cycle B: settle what can be settled. */
void ch_step(struct channel *ch, uint64_t B);
/* Radio m stopped at `at` (its mote crashed or halted). */
void ch_stop(struct channel *ch, int m, uint64_t at);
/* End of the run at cycle `end`. */
void ch_finish(struct channel *ch, uint64_t end);

const struct ch_stats *ch_stats(const struct channel *ch, int m);
uint64_t ch_frames_in_flight(const struct channel *ch);

#endif
