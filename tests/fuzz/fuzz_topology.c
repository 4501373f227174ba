/* libFuzzer harness for the simulator's topology loader,
 * sim_radio_load_topology (tossim/core/sim_radio.c), linked with the core
 * files it needs (sim_core.c, sim_energy.c, sim_serial.c) and the two entry
 * points a nesC program would provide (sim_stubs.c).
 *
 * The input is the text of a topology file, read by a simulation of
 * FUZZ_MOTES motes. Properties:
 *  - it returns 0 or -1; on -1 sim_last_error() is a non-empty one-line
 *    message naming the file;
 *  - on 0, the links are exactly those the file describes, read here from
 *    the format in sim_radio.h: a link exists iff a gain or loss line names
 *    the pair, its gain is the last gain line's value (0 if none), its loss
 *    the last loss line's value (0 if none);
 *  - no out-of-bounds access or leak (ASan, LeakSanitizer).
 *
 * A line longer than the loader's 511 characters is refused (not read as
 * two lines), and so is a link from a mote to itself. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "sim_core.h"
#include "sim_radio.h"
#include "fuzz_check.h"

#define FUZZ_MOTES 5
#define LOADER_LINE_MAX 511   /* fgets into char[512] */

static int memfd = -1;
static char memfd_path[64];

typedef struct {
  int present;
  double gain, loss;
} model_link_t;

static int model_mote(const char *tok, int *out)
{
  char *end;
  long v;
  errno = 0;
  v = strtol(tok, &end, 10);
  if (errno || *end || end == tok || v < 0 || v >= FUZZ_MOTES)
    return -1;
  *out = (int)v;
  return 0;
}

/* The file as sim_radio.h describes it: 1 accepted (links in m), 0 refused,
 * -1 for what the model does not judge. */
static int model(const char *text, model_link_t m[FUZZ_MOTES][FUZZ_MOTES])
{
  memset(m, 0, sizeof(model_link_t) * FUZZ_MOTES * FUZZ_MOTES);
  while (*text) {
    const char *nl = strchr(text, '\n');
    size_t len = nl ? (size_t)(nl - text) + 1 : strlen(text);
    char line[4096], *tok[5], *save, *t;
    int n = 0, src, dst;
    if (len > LOADER_LINE_MAX)
      return 0;
    if (len >= sizeof line)
      return -1;
    memcpy(line, text, len);
    line[len] = '\0';
    text += len;
    if ((t = strchr(line, '#')))
      *t = '\0';
    for (t = strtok_r(line, " \t\r\n", &save); t; t = strtok_r(NULL, " \t\r\n", &save))
      tok[n < 5 ? n++ : 4] = t;
    if (n == 0 || strcmp(tok[0], "noise") == 0)
      continue;
    if ((strcmp(tok[0], "gain") && strcmp(tok[0], "loss")) || n != 4)
      return 0;
    if (model_mote(tok[1], &src) || model_mote(tok[2], &dst))
      return 0;
    {
      char *end;
      double v;
      errno = 0;
      v = strtod(tok[3], &end);
      if (errno || *end || end == tok[3] || !isfinite(v))
        return 0;
      if (src == dst)
        return 0;
      if (tok[0][0] == 'g') {
        m[src][dst].gain = (float)v;
      } else {
        if (!(v >= 0.0 && v <= 1.0))
          return 0;
        m[src][dst].loss = (float)v;
      }
      m[src][dst].present = 1;
    }
  }
  return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  model_link_t m[FUZZ_MOTES][FUZZ_MOTES];
  char *text;
  int rc, want, s, d;

  if (memfd < 0) {
    memfd = memfd_create("fuzz-topology", 0);
    FUZZ_CHECK(memfd >= 0, "memfd_create failed");
    snprintf(memfd_path, sizeof memfd_path, "/proc/self/fd/%d", memfd);
  }
  FUZZ_CHECK(ftruncate(memfd, 0) == 0 && pwrite(memfd, data, size, 0) == (ssize_t)size,
             "cannot write the temporary file");
  FUZZ_CHECK(sim_init(FUZZ_MOTES) == 0, "sim_init: %s", sim_last_error());
  sim_set_error("%s", "");

  rc = sim_radio_load_topology(memfd_path);
  FUZZ_CHECK(rc == 0 || rc == -1, "returned %d", rc);
  if (rc) {
    const char *e = sim_last_error();
    FUZZ_CHECK(e[0] != '\0', "failed without a message");
    FUZZ_CHECK(strlen(e) < 512 && strchr(e, '\n') == NULL, "message is not one line: %s", e);
    FUZZ_CHECK(strncmp(e, memfd_path, strlen(memfd_path)) == 0 && e[strlen(memfd_path)] == ':',
               "message does not name the file: %s", e);
  }

  /* A NUL byte ends the model's string but not the loader's line. */
  if (memchr(data, '\0', size))
    return 0;
  text = malloc(size + 1);
  memcpy(text, data, size);
  text[size] = '\0';
  want = model(text, m);
  free(text);
  if (want < 0)
    return 0;
  FUZZ_CHECK(rc == (want ? 0 : -1), "loader returned %d, the format says %s (%s)", rc,
             want ? "accept" : "refuse", sim_last_error());
  if (rc)
    return 0;
  for (s = 0; s < FUZZ_MOTES; s++)
    for (d = 0; d < FUZZ_MOTES; d++) {
      int c = sim_radio_connected(s, d);
      FUZZ_CHECK(c == m[s][d].present, "link %d -> %d: connected %d, the file says %d", s, d, c,
                 m[s][d].present);
      if (!c)
        continue;
      FUZZ_CHECK(sim_radio_gain(s, d) == m[s][d].gain, "link %d -> %d: gain %g, the file says %g", s,
                 d, sim_radio_gain(s, d), m[s][d].gain);
      FUZZ_CHECK(sim_radio_loss(s, d) == m[s][d].loss, "link %d -> %d: loss %g, the file says %g", s,
                 d, sim_radio_loss(s, d), m[s][d].loss);
    }
  return 0;
}
