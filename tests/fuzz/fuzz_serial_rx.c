/* libFuzzer harness for the firmware's serial receive path: the nesC serial
 * stack (tos/lib/serial: HdlcTranslateP's deframing, SerialP's framing,
 * CRC and protocol dispatch, SerialActiveMessageP) and the platform's UART
 * byte receive (tossim/platform/SimUartP.nc), as compiled for the simulator
 * from apps/tests/SerialEcho (build/sim/app.c, -fnesc-simulate), linked with
 * the simulator core. Every input boots one mote and arrives as UART bytes
 * through sim_serial_inject at 57600 baud; the events run to the end.
 *
 * Input: byte 0 chooses the form. Even: the rest is the raw byte stream.
 * Odd: the rest is a list of frames, each a byte h and a body of h & 63
 * bytes (protocol byte first, no CRC), sent as 7E escaped(body, CRC) 7E;
 * h & 0x80 spoils the CRC. (A fuzzer seldom finds a right CRC by itself.)
 *
 * Properties, against a reading of the input made here from TEP 113 and
 * SerialP's stated limits (frames of at most RX_MAX = 40 bytes, protocols
 * 0x44 with a sequence byte and 0x45, dispatch 0 = AM, an AM packet of at
 * most TOSH_DATA_LENGTH = 28 bytes whose length field matches):
 *  - SerialEcho's Receive count is the number of AM type 6 packets;
 *  - what the mote writes is a well-formed TEP 113 stream: canonical
 *    escapes, every frame with a good CRC, only acks (0x43) and echoes (0x45
 *    AM type 6 to broadcast);
 *  - the acks carry the sequence numbers of accepted 0x44 frames, in order
 *    (a subsequence: SerialP holds one pending ack, so under a flood a newer
 *    one replaces an older one), the last one always sent;
 *  - the echoes are a subsequence of the packets received, the first one
 *    echoed, and as many as SerialEcho counted;
 *  - the event queue empties, no out-of-bounds access (ASan, in the nesC
 *    code too), no undefined behaviour (UBSan).
 * Built with -DFUZZ_SERIAL_STRICT (scripts/fuzz --strict) a raw stream is
 * sent as it is: SerialP then takes bytes before the first flag as a frame
 * (after boot it is not waiting for a flag), which TEP 113 does not allow.
 * Reproducer: tests/fuzz/known/serial_rx/. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sim_core.h"
#include "sim_serial.h"
#include "fuzz_check.h"

#define RX_MAX 40
#define DATA_LENGTH 28
#define AM_HEADER 7
#define ECHO_TYPE 6
#define MAX_FRAMES 4096

/* SerialEcho's counters (one per simulated mote; this build has one). */
extern uint16_t SerialEchoC__received[1];
extern uint16_t SerialEchoC__echoed[1];

/* The linker defines these for the sections app_sections.h names; weak, as
 * a program may have no initialised variable (no data section) at all. */
extern char __start_fuzz_app_data[] __attribute__((weak)), __stop_fuzz_app_data[] __attribute__((weak));
extern char __start_fuzz_app_bss[] __attribute__((weak)), __stop_fuzz_app_bss[] __attribute__((weak));
static char *saved_data;

/* Raw copies: the sections hold ASan's red zones between variables. */
__attribute__((no_sanitize("address"))) static void copy_raw(char *to, const char *from, size_t n)
{
  for (size_t i = 0; i < n; i++)
    to[i] = from[i];
}

__attribute__((no_sanitize("address"))) static void zero_raw(char *to, size_t n)
{
  for (size_t i = 0; i < n; i++)
    to[i] = 0;
}

static void reset_program(void)
{
  size_t n = __start_fuzz_app_data ? (size_t)(__stop_fuzz_app_data - __start_fuzz_app_data) : 0;
  if (!saved_data) {
    saved_data = malloc(n ? n : 1);
    copy_raw(saved_data, __start_fuzz_app_data, n);
  }
  copy_raw(__start_fuzz_app_data, saved_data, n);
  FUZZ_CHECK(__start_fuzz_app_bss != NULL, "app.c was not compiled with app_sections.h");
  zero_raw(__start_fuzz_app_bss, (size_t)(__stop_fuzz_app_bss - __start_fuzz_app_bss));
}

static uint16_t crc16(const uint8_t *p, size_t n)
{
  uint16_t crc = 0;
  while (n--) {
    crc ^= (uint16_t)(*p++ << 8);
    for (int b = 0; b < 8; b++)
      crc = (uint16_t)(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

typedef struct {
  uint8_t body[RX_MAX + 1];
  size_t len;         /* unescaped bytes between the flags, CRC included */
  int overflow;       /* longer than RX_MAX */
  int canonical;      /* escapes only for 7E and 7D */
  int bad_escape;     /* an escape right before the flag */
} frame_t;

typedef struct {
  frame_t f[MAX_FRAMES];
  int n;
  size_t outside;      /* bytes before the first flag */
} frames_t;

/* Splits a stream at its flags, undoing escapes as HdlcTranslateP does (an
 * escape applies to the next non-flag byte; a flag ends the frame). */
static void deframe(const uint8_t *s, size_t n, frames_t *out)
{
  frame_t cur;
  int in = 0, esc = 0;
  out->n = 0;
  out->outside = 0;
  memset(&cur, 0, sizeof cur);
  for (size_t i = 0; i < n; i++) {
    uint8_t b = s[i];
    if (b == 0x7E) {
      if (in && (cur.len || cur.overflow || esc) && out->n < MAX_FRAMES) {
        cur.bad_escape = esc;
        out->f[out->n++] = cur;
      }
      memset(&cur, 0, sizeof cur);
      cur.canonical = 1;
      in = 1;
      esc = 0;
    } else if (!in) {
      out->outside++;
    } else if (b == 0x7D) {
      if (esc)
        cur.canonical = 0;
      esc = 1;
    } else {
      if (esc && b != 0x5E && b != 0x5D)
        cur.canonical = 0;
      b = esc ? b ^ 0x20 : b;
      esc = 0;
      if (cur.len < RX_MAX)
        cur.body[cur.len++] = b;
      else
        cur.overflow = 1;
    }
  }
}

static int crc_ok(const frame_t *f)
{
  return f->len >= 3 && crc16(f->body, f->len - 2) == (f->body[f->len - 2] | f->body[f->len - 1] << 8);
}

typedef struct {
  const uint8_t *p;
  uint8_t len;
} packet_t;

static uint8_t stream[1 << 16];
static packet_t got[MAX_FRAMES], echoes[MAX_FRAMES];
static int acks_want[MAX_FRAMES], acks_got[MAX_FRAMES];
static frames_t in_frames, out_frames;

static size_t build_stream(const uint8_t *data, size_t size)
{
  size_t n = 0, at = 1;
  if (!(data[0] & 1)) {
#ifndef FUZZ_SERIAL_STRICT
    /* SerialP takes bytes as a frame before it has seen any flag (a known
     * fault, checked with -DFUZZ_SERIAL_STRICT): start the stream with one. */
    if (size > 1 && data[1] != 0x7E)
      stream[n++] = 0x7E;
#endif
    memcpy(stream + n, data + 1, size - 1);
    return n + size - 1;
  }
  while (at < size && n + 2 * 66 + 2 < sizeof stream) {
    uint8_t h = data[at++], body[66];
    size_t len = h & 63;
    if (len > size - at)
      len = size - at;
    memcpy(body, data + at, len);
    at += len;
    uint16_t crc = crc16(body, len);
    if (h & 0x80)
      crc ^= 1;
    body[len] = (uint8_t)crc;
    body[len + 1] = (uint8_t)(crc >> 8);
    stream[n++] = 0x7E;
    for (size_t i = 0; i < len + 2; i++) {
      if (body[i] == 0x7E || body[i] == 0x7D) {
        stream[n++] = 0x7D;
        stream[n++] = body[i] ^ 0x20;
      } else {
        stream[n++] = body[i];
      }
    }
    stream[n++] = 0x7E;
  }
  return n;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  size_t n, out_len;
  int n_got = 0, n_acks_want = 0, n_acks = 0, n_echoes = 0;
  uint64_t events = 0;
  const uint8_t *out;

  if (size < 1 || size > 8192)
    return 0;
  n = build_stream(data, size);

  reset_program();
  FUZZ_CHECK(sim_init(1) == 0, "sim_init: %s", sim_last_error());
  sim_seed(1);
  sim_mote_boot_at(0, 0);
  FUZZ_CHECK(sim_serial_inject(0, stream, n, SIM_TICKS_PER_SEC / 1000) == 0, "inject");
  while (sim_run_next_event())
    FUZZ_CHECK(++events < 100000 + 20 * (uint64_t)n, "%llu events and the queue is not empty",
               (unsigned long long)events);

  /* What the mote should have taken in. */
  deframe(stream, n, &in_frames);
  for (int i = 0; i < in_frames.n; i++) {
    const frame_t *f = &in_frames.f[i];
    uint8_t proto = f->body[0];
    if (f->overflow || f->len < 4 || !crc_ok(f) || (proto != 0x44 && proto != 0x45) ||
        (proto == 0x44 && f->len < 5))
      continue;
    if (proto == 0x44)
      acks_want[n_acks_want++] = f->body[1];
    const uint8_t *d = f->body + (proto == 0x44 ? 2 : 1);   /* dispatch byte */
    size_t len = f->len - 2 - (size_t)(d - f->body) - 1;     /* after the dispatch, less the CRC */
    if (d[0] != 0 || len < AM_HEADER || len - AM_HEADER > DATA_LENGTH || d[1 + 4] != len - AM_HEADER)
      continue;
    if (d[1 + 6] == ECHO_TYPE)
      got[n_got++] = (packet_t){ d + 1 + AM_HEADER, (uint8_t)(len - AM_HEADER) };
  }
  FUZZ_CHECK(SerialEchoC__received[0] == n_got, "SerialEcho received %u packets of type %d, the input holds %d",
             SerialEchoC__received[0], ECHO_TYPE, n_got);

  /* What it wrote. */
  out = sim_serial_output(0, &out_len);
  FUZZ_CHECK(out_len == 0 || out[0] == 0x7E, "output starts outside a frame");
  deframe(out, out_len, &out_frames);
  FUZZ_CHECK(out_len == 0 || out[out_len - 1] == 0x7E, "output ends inside a frame");
  for (int i = 0; i < out_frames.n; i++) {
    const frame_t *f = &out_frames.f[i];
    FUZZ_CHECK(f->canonical && !f->bad_escape && !f->overflow, "output frame %d is badly escaped", i);
    FUZZ_CHECK(crc_ok(f), "output frame %d has a bad CRC", i);
    if (f->body[0] == 0x43) {
      FUZZ_CHECK(f->len == 4, "ack frame of %zu bytes", f->len);
      acks_got[n_acks++] = f->body[1];
      continue;
    }
    FUZZ_CHECK(f->body[0] == 0x45 && f->len >= 3 + 1 + AM_HEADER && f->body[1] == 0,
               "output frame %d is neither an ack nor an AM packet", i);
    const uint8_t *h = f->body + 2;
    uint8_t len = (uint8_t)(f->len - 2 - 2 - AM_HEADER);
    FUZZ_CHECK(h[0] == 0xFF && h[1] == 0xFF && h[4] == len && h[6] == ECHO_TYPE,
               "output frame %d is not an echo to broadcast", i);
    echoes[n_echoes++] = (packet_t){ h + AM_HEADER, len };
  }
  FUZZ_CHECK(n_echoes == SerialEchoC__echoed[0], "%d echoes written, SerialEcho counted %u", n_echoes,
             SerialEchoC__echoed[0]);
  FUZZ_CHECK(n_echoes <= n_got && (n_got == 0 || n_echoes > 0), "%d echoes of %d packets", n_echoes, n_got);
  for (int i = 0, j = 0; i < n_echoes; i++, j++) {
    while (j < n_got && (got[j].len != echoes[i].len || memcmp(got[j].p, echoes[i].p, got[j].len)))
      j++;
    FUZZ_CHECK(j < n_got, "echo %d is not a packet received (in order)", i);
    FUZZ_CHECK(i > 0 || j == 0, "the first packet was not the first echoed");
  }
  FUZZ_CHECK(n_acks <= n_acks_want && (n_acks_want == 0 || n_acks > 0), "%d acks for %d frames", n_acks,
             n_acks_want);
  for (int i = 0, j = 0; i < n_acks; i++, j++) {
    while (j < n_acks_want && acks_want[j] != acks_got[i])
      j++;
    FUZZ_CHECK(j < n_acks_want, "ack %d (seq %d) answers no frame (in order)", i, acks_got[i]);
  }
  FUZZ_CHECK(n_acks == 0 || acks_got[n_acks - 1] == acks_want[n_acks_want - 1], "the last ack is not sent");
  return 0;
}
