/*
 * channel: bits on the air between the simulated radios (see channel.h).
 *
 * Transmissions are kept as bursts (one per entry into TX mode) with the
 * last few bytes their transmitter put on the air, in a short list of the
 * bursts that may still matter to a receiver's sampling window; a burst
 * leaves the list a few byte times after it ended. A receiver's tick looks
 * at that list only: with nobody on the air it costs one random byte.
 *
 * Per receiver and transmitter the channel keeps the runs of consecutive
 * clean samples from that transmitter and of collided ones; a frame is
 * heard cleanly when one run of clean samples spans it from the first sync
 * bit to the last CRC bit. Frames are judged a few byte times after their
 * end, when every receiver has sampled past it.
 */
#include "channel.h"
#include "cc1000_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RING 8			/* bytes of a burst kept for sampling */
#define IV 6			/* runs kept per receiver and transmitter */
#define JUDGE_AFTER (3 * CH_BYTE_CYCLES)	/* frame end to judgement */
#define KEEP_AFTER (5 * CH_BYTE_CYCLES)		/* burst end to forgetting it */

enum { P_SEARCH, P_HEADER, P_PAYLOAD, P_CRC };

struct ivals {
	uint64_t start[IV], last[IV];
	int n, head;
};

struct burst {
	int mote;
	uint64_t start, end, first_tick;
	double freq;
	uint64_t nbytes;
	int16_t ring[RING];	/* -1: the MCU's SPI was off at that tick */
	uint8_t *lost;		/* per receiver: this burst is lost on that link */
	/* the frame reader */
	uint32_t w;
	uint64_t nbits, fs_bit;
	int pstate, sync_seen, ack_seen;
	uint8_t cur, hdr[7], crcb[2];
	int curbits, nhdr, len, npay, ncrc;
	uint16_t crc;
	/* bytes for the trace */
	uint8_t *bytes;
	size_t nb, cap;
	struct burst *next_free;
};

struct frame {
	int mote;
	struct burst *b;
	uint64_t fs, fe;
	int crc_ok;
	struct frame *next;
};

struct radio {
	int mode, stopped;
	int pa_on;		/* PA_POW non-zero: in TX the chip radiates */
	uint64_t rx_since;
	double rx_hz, tx_hz;
	struct burst *cur;
	uint64_t rng, rssi_rng;
	struct ch_stats st;
};

struct channel {
	int n;
	uint16_t *ids;
	double *gain, *gain_mw, *loss;
	uint8_t *linked;
	struct radio *r;
	struct ivals *clean, *coll;	/* [receiver * n + transmitter] */
	struct burst **active;
	int nactive, capactive;
	struct burst **cand, **heard;	/* ch_tick's scratch, capactive each */
	struct burst *free_bursts;
	struct frame *frames;
	uint64_t in_flight;
	uint64_t rng;
	double capture_ratio;		/* CH_CAPTURE_DB as a power ratio */
	FILE *trace;
};

/* ---- random numbers (splitmix64: small, fast, and the same everywhere) ---- */

static uint64_t next_random(uint64_t *s)
{
	uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
	return z ^ (z >> 31);
}

static double unit_random(uint64_t *s)
{
	return (double)(next_random(s) >> 11) * (1.0 / 9007199254740992.0);
}

/* ---- runs of samples ---- */

static void iv_add(struct ivals *v, uint64_t t)
{
	if (v->n && v->last[v->head] + CH_BIT_CYCLES == t) {
		v->last[v->head] = t;
		return;
	}
	v->head = (v->head + 1) % IV;
	v->start[v->head] = v->last[v->head] = t;
	if (v->n < IV)
		v->n++;
}

/* A run with a sample in the first bit slot [a, a + bit) and one in the last
 * [b - bit, b): every bit of [a, b) was sampled in it. */
static int iv_covers(const struct ivals *v, uint64_t a, uint64_t b)
{
	for (int k = 0; k < v->n; k++) {
		int i = (v->head - k + IV) % IV;
		if (v->start[i] < a + CH_BIT_CYCLES && v->last[i] + CH_BIT_CYCLES >= b)
			return 1;
	}
	return 0;
}

static int iv_overlaps(const struct ivals *v, uint64_t a, uint64_t b)
{
	for (int k = 0; k < v->n; k++) {
		int i = (v->head - k + IV) % IV;
		if (v->start[i] < b && v->last[i] >= a)
			return 1;
	}
	return 0;
}

/* ---- set-up ---- */

struct channel *ch_new(int n, const uint16_t *ids, uint64_t seed, FILE *trace)
{
	struct channel *ch = calloc(1, sizeof(*ch));
	if (!ch)
		return NULL;
	ch->n = n;
	ch->ids = malloc(sizeof(uint16_t) * n);
	ch->gain = malloc(sizeof(double) * n * n);
	ch->gain_mw = malloc(sizeof(double) * n * n);
	ch->loss = calloc((size_t)n * n, sizeof(double));
	ch->linked = calloc((size_t)n * n, 1);
	ch->r = calloc(n, sizeof(struct radio));
	ch->clean = calloc((size_t)n * n, sizeof(struct ivals));
	ch->coll = calloc((size_t)n * n, sizeof(struct ivals));
	if (!ch->ids || !ch->gain || !ch->gain_mw || !ch->loss || !ch->linked || !ch->r || !ch->clean || !ch->coll) {
		ch_free(ch);
		return NULL;
	}
	memcpy(ch->ids, ids, sizeof(uint16_t) * n);
	ch->trace = trace;
	ch->capture_ratio = pow(10.0, CH_CAPTURE_DB / 10.0);
	ch->rng = seed ^ 0x6C696E6B6C6F7373ULL;	/* the loss decisions */
	next_random(&ch->rng);
	for (int m = 0; m < n; m++) {
		struct radio *r = &ch->r[m];
		r->mode = CC_MODE_POWER_DOWN;
		r->rng = seed * 1000003ULL + 2 * (uint64_t)m + 1;
		r->rssi_rng = (seed ^ 0x7273736900000000ULL) * 999983ULL + 2 * (uint64_t)m + 1;
		next_random(&r->rng);
		next_random(&r->rssi_rng);
	}
	for (int s = 0; s < n; s++)
		for (int d = 0; d < n; d++) {
			ch_set_gain(ch, s, d, CH_DEFAULT_GAIN_DBM);
		}
	return ch;
}

static void free_burst_memory(struct burst *b)
{
	free(b->lost);
	free(b->bytes);
	free(b);
}

void ch_free(struct channel *ch)
{
	if (!ch)
		return;
	for (int i = 0; i < ch->nactive; i++)
		free_burst_memory(ch->active[i]);
	while (ch->free_bursts) {
		struct burst *b = ch->free_bursts;
		ch->free_bursts = b->next_free;
		free_burst_memory(b);
	}
	while (ch->frames) {
		struct frame *f = ch->frames;
		ch->frames = f->next;
		free(f);
	}
	free(ch->active);
	free(ch->cand);
	free(ch->heard);
	free(ch->ids);
	free(ch->gain);
	free(ch->gain_mw);
	free(ch->loss);
	free(ch->linked);
	free(ch->r);
	free(ch->clean);
	free(ch->coll);
	free(ch);
}

void ch_clear_links(struct channel *ch)
{
	memset(ch->linked, 0, (size_t)ch->n * ch->n);
}

void ch_set_gain(struct channel *ch, int src, int dst, double dbm)
{
	ch->gain[src * ch->n + dst] = dbm;
	ch->gain_mw[src * ch->n + dst] = pow(10.0, dbm / 10.0);
	ch->linked[src * ch->n + dst] = src != dst;
}

static int audible(const struct channel *ch, int src, int dst)
{
	return ch->gain[src * ch->n + dst] >= CH_SENSITIVITY_DBM;
}

int ch_has_link(const struct channel *ch, int src, int dst)
{
	return ch->linked[src * ch->n + dst];
}

void ch_set_loss(struct channel *ch, int src, int dst, double p)
{
	ch->loss[src * ch->n + dst] = p;
}

void ch_set_loss_all(struct channel *ch, double p)
{
	for (int i = 0; i < ch->n * ch->n; i++)
		ch->loss[i] = p;
}

const struct ch_stats *ch_stats(const struct channel *ch, int m)
{
	return &ch->r[m].st;
}

uint64_t ch_frames_in_flight(const struct channel *ch)
{
	return ch->in_flight;
}

/* ---- bursts ---- */

static struct burst *new_burst(struct channel *ch)
{
	struct burst *b = ch->free_bursts;
	if (b) {
		uint8_t *lost = b->lost, *bytes = b->bytes;
		size_t cap = b->cap;
		ch->free_bursts = b->next_free;
		memset(b, 0, sizeof(*b));
		b->lost = lost;
		b->bytes = bytes;
		b->cap = cap;
		memset(b->lost, 0, ch->n);
	} else {
		b = calloc(1, sizeof(*b));
		if (!b || !(b->lost = calloc(ch->n, 1))) {
			fprintf(stderr, "mica2-net: out of memory\n");
			exit(1);
		}
	}
	if (ch->nactive == ch->capactive) {
		/* A receiver may hear every burst of the list at once. */
		ch->capactive = ch->capactive ? 2 * ch->capactive : 16;
		ch->active = realloc(ch->active, sizeof(*ch->active) * ch->capactive);
		ch->cand = realloc(ch->cand, sizeof(*ch->cand) * ch->capactive);
		ch->heard = realloc(ch->heard, sizeof(*ch->heard) * ch->capactive);
		if (!ch->active || !ch->cand || !ch->heard) {
			fprintf(stderr, "mica2-net: out of memory\n");
			exit(1);
		}
	}
	ch->active[ch->nactive++] = b;
	return b;
}

static void start_burst(struct channel *ch, int m, uint64_t at)
{
	struct radio *r = &ch->r[m];
	struct burst *b = new_burst(ch);
	b->mote = m;
	b->start = at;
	b->end = CH_NEVER;
	b->first_tick = CH_NEVER;
	b->freq = r->tx_hz;
	/* Loss is decided per burst and link, receivers in order. */
	for (int d = 0; d < ch->n; d++) {
		double p = ch->loss[m * ch->n + d];
		if (ch->linked[m * ch->n + d] && p > 0.0)
			b->lost[d] = unit_random(&ch->rng) < p;
	}
	r->cur = b;
	r->st.tx_bursts++;
}

static void trace_burst(struct channel *ch, const struct burst *b)
{
	if (!b->nb)
		return;		/* nothing went on the air */
	fprintf(ch->trace, "tx: %u %llu ", ch->ids[b->mote], (unsigned long long)b->start);
	for (size_t i = 0; i < b->nb; i++)
		fprintf(ch->trace, "%02x", b->bytes[i]);
	fputc('\n', ch->trace);
}

static void end_burst(struct channel *ch, int m, uint64_t at)
{
	struct radio *r = &ch->r[m];
	struct burst *b = r->cur;
	if (!b)
		return;
	b->end = at;
	if (b->ack_seen && !b->sync_seen)
		r->st.acks_sent++;
	if (ch->trace)
		trace_burst(ch, b);
	r->cur = NULL;
}

static void crc_byte(uint16_t *crc, uint8_t v)
{
	*crc ^= (uint16_t)v << 8;
	for (int i = 0; i < 8; i++)
		*crc = (*crc & 0x8000) ? (uint16_t)(*crc << 1 ^ 0x1021) : (uint16_t)(*crc << 1);
}

static void frame_read(struct channel *ch, struct burst *b)
{
	struct frame *f = calloc(1, sizeof(*f)), **tail = &ch->frames;
	if (!f) {
		fprintf(stderr, "mica2-net: out of memory\n");
		exit(1);
	}
	f->mote = b->mote;
	f->b = b;
	f->fs = b->first_tick + CH_BIT_CYCLES * b->fs_bit;
	f->fe = b->first_tick + CH_BIT_CYCLES * b->nbits;
	f->crc_ok = b->crc == (uint16_t)(b->crcb[0] | b->crcb[1] << 8);
	while (*tail)
		tail = &(*tail)->next;
	*tail = f;
}

/* The transmitter's own view of what it sends: sync at any bit offset after
 * at least 16 bits of preamble, then header, payload and CRC. */
static void read_byte(struct channel *ch, struct burst *b, int v)
{
	if (v < 0) {
		b->pstate = P_SEARCH;
		b->w = 0;
		b->nbits += 8;
		return;
	}
	for (int i = 7; i >= 0; i--) {
		int bit = (v >> i) & 1;
		b->w = b->w << 1 | (uint32_t)bit;
		b->nbits++;
		if (b->pstate == P_SEARCH) {
			if ((b->w & 0xFFFFFF) == 0xABBA83)
				b->ack_seen = 1;
			if (b->nbits >= 32 && (b->w & 0xFFFF) == 0x33CC &&
			    ((b->w >> 16) == 0xAAAA || (b->w >> 16) == 0x5555)) {
				b->sync_seen = 1;
				b->fs_bit = b->nbits - 16;
				b->pstate = P_HEADER;
				b->cur = 0;
				b->curbits = b->nhdr = b->npay = b->ncrc = 0;
				b->crc = 0;
			}
			continue;
		}
		b->cur = (uint8_t)(b->cur << 1 | bit);
		if (++b->curbits < 8)
			continue;
		b->curbits = 0;
		switch (b->pstate) {
		case P_HEADER:
			b->hdr[b->nhdr++] = b->cur;
			crc_byte(&b->crc, b->cur);
			if (b->nhdr == 7) {
				b->len = b->hdr[4];
				b->pstate = b->len ? P_PAYLOAD : P_CRC;
			}
			break;
		case P_PAYLOAD:
			crc_byte(&b->crc, b->cur);
			if (++b->npay == b->len)
				b->pstate = P_CRC;
			break;
		default:
			b->crcb[b->ncrc++] = b->cur;
			if (b->ncrc == 2) {
				frame_read(ch, b);
				b->pstate = P_SEARCH;
				b->w = 0;
			}
			break;
		}
	}
}

/* ---- modes and frequencies ---- */

void ch_mode(struct channel *ch, int m, int old_mode, int new_mode, uint64_t at)
{
	struct radio *r = &ch->r[m];
	(void)old_mode;
	if (r->stopped)
		return;
	if (r->cur)
		end_burst(ch, m, at);
	r->mode = new_mode;
	if (new_mode == CC_MODE_RX)
		r->rx_since = at;
	else if (new_mode == CC_MODE_TX && r->pa_on)
		start_burst(ch, m, at);
}

/* PA_POW 0 turns the power amplifier off: the firmware holds it there while
 * it calibrates the TX synthesizer and for the 250 us a switch to TX takes
 * to settle, so that nothing goes on the air then. A TX mode radiates only
 * while PA_POW is not 0. */
void ch_power(struct channel *ch, int m, int pa_on, uint64_t at)
{
	struct radio *r = &ch->r[m];
	if (r->stopped || r->pa_on == pa_on)
		return;
	r->pa_on = pa_on;
	if (r->mode != CC_MODE_TX)
		return;
	if (pa_on)
		start_burst(ch, m, at);
	else
		end_burst(ch, m, at);
}

void ch_frequencies(struct channel *ch, int m, double rx_hz, double tx_hz)
{
	struct radio *r = &ch->r[m];
	r->rx_hz = rx_hz;
	r->tx_hz = tx_hz;
	if (r->cur)
		r->cur->freq = tx_hz;
}

static int same_channel(double a, double b)
{
	return a != 0.0 && b != 0.0 && fabs(a - b) <= CH_SAME_CHANNEL_HZ;
}

/* The bit burst b has on the air at t, or -1 when it has none there (its
 * first byte not yet out, or the MCU's SPI off). */
static int burst_bit(const struct burst *b, uint64_t t)
{
	uint64_t idx, off;
	int v;
	if (b->first_tick == CH_NEVER || t < b->first_tick)
		return -1;
	off = t - b->first_tick;
	idx = off / CH_BYTE_CYCLES;
	if (idx >= b->nbytes || idx + RING < b->nbytes)
		return -1;
	v = b->ring[idx % RING];
	if (v < 0)
		return -1;
	return (v >> (7 - (off % CH_BYTE_CYCLES) / CH_BIT_CYCLES)) & 1;
}

static void keep_byte(struct burst *b, uint8_t v)
{
	if (b->nb == b->cap) {
		b->cap = b->cap ? 2 * b->cap : 64;
		b->bytes = realloc(b->bytes, b->cap);
		if (!b->bytes) {
			fprintf(stderr, "mica2-net: out of memory\n");
			exit(1);
		}
	}
	b->bytes[b->nb++] = v;
}

uint8_t ch_tick(struct channel *ch, int m, uint64_t T, int spi_on, uint8_t tx_byte)
{
	struct radio *r = &ch->r[m];
	struct burst **cand = ch->cand;
	int ncand = 0;
	uint64_t w0;
	uint8_t noise, out = 0;

	if (r->stopped)
		return 0;
	if (r->mode == CC_MODE_TX && r->cur) {
		struct burst *b = r->cur;
		int v = spi_on ? tx_byte : -1;
		if (b->first_tick == CH_NEVER)
			b->first_tick = T;
		b->ring[b->nbytes % RING] = (int16_t)v;
		b->nbytes++;
		read_byte(ch, b, v);
		if (spi_on) {
			r->st.tx_bytes++;
			if (ch->trace)
				keep_byte(b, tx_byte);
		}
		return tx_byte;
	}

	noise = (uint8_t)next_random(&r->rng);
	if (r->mode != CC_MODE_RX || T < 2 * CH_BYTE_CYCLES)
		return noise;
	r->st.rx_bytes++;
	w0 = T - 2 * CH_BYTE_CYCLES;
	for (int i = 0; i < ch->nactive; i++) {
		struct burst *b = ch->active[i];
		if (b->mote != m && b->start < T - CH_BYTE_CYCLES && b->end > w0 &&
		    ch->linked[b->mote * ch->n + m])
			cand[ncand++] = b;
	}
	if (!ncand)
		return noise;	/* inverted noise is noise */

	for (int i = 0; i < 8; i++) {
		uint64_t t = w0 + CH_BIT_CYCLES / 2 + (uint64_t)CH_BIT_CYCLES * i;
		int bit = (noise >> (7 - i)) & 1;
		if (t >= r->rx_since) {
			struct burst **heard = ch->heard;
			int nheard = 0;
			for (int k = 0; k < ncand; k++) {
				struct burst *b = cand[k];
				if (b->start <= t && t < b->end && same_channel(b->freq, r->rx_hz) &&
				    !b->lost[m])
					heard[nheard++] = b;
			}
			if (nheard == 1) {
				/* alone: heard when strong enough, else noise */
				if (audible(ch, heard[0]->mote, m)) {
					int v = burst_bit(heard[0], t);
					iv_add(&ch->clean[m * ch->n + heard[0]->mote], t);
					if (v >= 0)
						bit = v;
				}
			} else if (nheard > 1) {
				/* the strongest captures the receiver when it is
				 * CH_CAPTURE_DB above the others together */
				int best = 0;
				double total = 0.0, strongest = 0.0;
				for (int k = 0; k < nheard; k++) {
					double mw = ch->gain_mw[heard[k]->mote * ch->n + m];
					total += mw;
					if (mw > strongest) {
						strongest = mw;
						best = k;
					}
				}
				if (!audible(ch, heard[best]->mote, m) ||
				    strongest < ch->capture_ratio * (total - strongest))
					best = -1;
				for (int k = 0; k < nheard; k++) {
					if (k != best) {
						iv_add(&ch->coll[m * ch->n + heard[k]->mote], t);
					} else {
						int v = burst_bit(heard[k], t);
						iv_add(&ch->clean[m * ch->n + heard[k]->mote], t);
						if (v >= 0)
							bit = v;
					}
				}
			}
		}
		out = (uint8_t)(out << 1 | bit);
	}
	return (uint8_t)~out;
}

/* RSSI counts the carriers on the receiver's channel: the same 20 kHz match
 * as for its bits (CH_SAME_CHANNEL_HZ). The CC1000's IF filter is wider
 * than that, so on the chip a carrier a channel or so away would raise RSSI
 * a little too; not modelled. A 914 MHz sender does not raise it at 434. */
double ch_power_dbm(struct channel *ch, int m, uint64_t t)
{
	struct radio *r = &ch->r[m];
	double noise = CH_NOISE_FLOOR_DBM + CH_NOISE_JITTER_DB * (2.0 * unit_random(&r->rssi_rng) - 1.0);
	double mw = pow(10.0, noise / 10.0);
	for (int i = 0; i < ch->nactive; i++) {
		struct burst *b = ch->active[i];
		if (b->mote != m && b->start <= t && t < b->end && ch->linked[b->mote * ch->n + m] &&
		    same_channel(b->freq, r->rx_hz))
			mw += pow(10.0, ch->gain[b->mote * ch->n + m] / 10.0);
	}
	return 10.0 * log10(mw);
}

/* ---- judging frames, forgetting bursts ---- */

static void judge(struct channel *ch, const struct frame *f)
{
	const struct burst *b = f->b;
	struct ch_stats *tx = &ch->r[f->mote].st;
	if (b->end < f->fe) {
		tx->frames_truncated++;
		return;
	}
	tx->frames_sent++;
	if (!f->crc_ok)
		tx->frames_sent_bad_crc++;
	for (int d = 0; d < ch->n; d++) {
		struct ch_stats *rx = &ch->r[d].st;
		if (!ch->linked[f->mote * ch->n + d])
			continue;
		if (iv_covers(&ch->clean[d * ch->n + f->mote], f->fs, f->fe))
			rx->frames_heard++;
		else if (!audible(ch, f->mote, d))
			rx->missed_weak++;
		else if (b->lost[d])
			rx->missed_loss++;
		else if (iv_overlaps(&ch->coll[d * ch->n + f->mote], f->fs, f->fe))
			rx->missed_collision++;
		else
			rx->missed_not_listening++;
	}
}

static void judge_frames(struct channel *ch, uint64_t B, int all)
{
	struct frame **p = &ch->frames;
	while (*p) {
		struct frame *f = *p;
		if (f->fe + JUDGE_AFTER <= B) {
			judge(ch, f);
		} else if (all) {
			ch->in_flight++;
		} else {
			p = &f->next;
			continue;
		}
		*p = f->next;
		free(f);
	}
}

void ch_step(struct channel *ch, uint64_t B)
{
	int k = 0;
	judge_frames(ch, B, 0);
	for (int i = 0; i < ch->nactive; i++) {
		struct burst *b = ch->active[i];
		if (b->end != CH_NEVER && b->end + KEEP_AFTER <= B) {
			b->next_free = ch->free_bursts;
			ch->free_bursts = b;
		} else {
			ch->active[k++] = b;
		}
	}
	ch->nactive = k;
}

void ch_stop(struct channel *ch, int m, uint64_t at)
{
	struct radio *r = &ch->r[m];
	if (r->stopped)
		return;
	end_burst(ch, m, at);
	r->mode = -1;
	r->stopped = 1;
}

void ch_finish(struct channel *ch, uint64_t end)
{
	for (int m = 0; m < ch->n; m++)
		end_burst(ch, m, end);
	judge_frames(ch, end, 1);
}
