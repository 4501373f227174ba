/* libFuzzer harness for the light-grid setting loader (lib/lightgrid/lg_setting.c).
 *
 * The input is the text of a setting file. Properties:
 *  - lg_setting_parse either returns 0 with a setting that meets every
 *    invariant the loader promises (lightgrid.h), or returns -1 with a
 *    non-empty, NUL-terminated one-line message naming the file, and leaves
 *    *s untouched;
 *  - the message is the same whatever the room for it: a smaller err buffer
 *    holds a prefix of it (exactly errlen bytes are allocated, so ASan sees
 *    any write past them), and err = NULL is accepted;
 *  - lg_setting_load on the same bytes in a file gives the same result, the
 *    same setting and the same message (for inputs without a NUL byte, which
 *    ends a string but not a file);
 *  - for an accepted setting, the local rewards add up to the global reward
 *    for joint actions drawn from the input (the loader's reason for its
 *    divisibility rule), and the coordination graph is symmetric. */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "lightgrid.h"
#include "fuzz_check.h"

#define PATH_LABEL "fuzz.setting"

static int memfd = -1;
static char memfd_path[64];

static void check_message(const char *err, size_t cap, const char *path)
{
  size_t len = strnlen(err, cap);
  FUZZ_CHECK(len < cap, "error message not NUL-terminated within %zu bytes", cap);
  FUZZ_CHECK(len > 0, "failure with an empty error message");
  FUZZ_CHECK(strncmp(err, path, strlen(path)) == 0 && err[strlen(path)] == ':',
             "message does not start with '%s:': %s", path, err);
  FUZZ_CHECK(strchr(err, '\n') == NULL, "message is not one line: %s", err);
}

static int is_printable(const char *s)
{
  for (; *s; s++)
    if ((unsigned char)*s < 0x20 || (unsigned char)*s > 0x7e)
      return 0;
  return 1;
}

static void check_setting(const lg_setting_t *s, const uint8_t *data, size_t size)
{
  int n = s->motes, i, j, lcm = 1;
  FUZZ_CHECK(memchr(s->name, '\0', sizeof s->name) != NULL, "name not NUL-terminated");
  FUZZ_CHECK(s->name[0] != '\0' && is_printable(s->name), "bad name '%s'", s->name);
  FUZZ_CHECK(s->rows == LG_ROOM_ROWS && s->cols == LG_ROOM_COLS, "grid %dx%d", s->rows, s->cols);
  FUZZ_CHECK(n >= 1 && n <= LG_MAX_MOTES, "motes = %d", n);
  for (i = 0; i < LG_MAX_MOTES; i++) {
    if (i < n) {
      FUZZ_CHECK(s->row[i] < s->rows && s->col[i] < s->cols, "mote %d off the grid", i + 1);
      for (j = 0; j < i; j++)
        FUZZ_CHECK(s->row[i] != s->row[j] || s->col[i] != s->col[j], "motes %d and %d share a cell",
                   j + 1, i + 1);
      FUZZ_CHECK(s->stochastic[i] <= 1, "stochastic[%d] = %d", i, s->stochastic[i]);
    } else {
      FUZZ_CHECK(s->row[i] == 0 && s->col[i] == 0 && s->stochastic[i] == 0,
                 "slot %d beyond motes = %d is not zero", i, n);
    }
  }
  FUZZ_CHECK(s->radius[0] == 0 && s->radius[1] <= s->radius[2] && s->radius[2] < LG_ROOM_ROWS,
             "radii %d %d %d", s->radius[0], s->radius[1], s->radius[2]);
  FUZZ_CHECK(s->cost[0] == 0, "cost[0] = %d", (int)s->cost[0]);
  FUZZ_CHECK(s->lit_once >= 0 && s->lit_once <= 1000000 && s->overlit >= 0 && s->overlit <= 1000000 &&
             s->dark >= 0 && s->dark <= 1000000 && s->cost[1] >= 0 && s->cost[1] <= 1000000 &&
             s->cost[2] >= 0 && s->cost[2] <= 1000000, "a weight out of 0..1000000");
  for (j = 2; j <= n; j++) {
    int a = lcm, b = j;
    while (b) { int t = a % b; a = b; b = t; }
    lcm = lcm / a * j;
  }
  FUZZ_CHECK(s->overlit % lcm == 0, "overlit %d not a multiple of %d", (int)s->overlit, lcm);

  /* local rewards add up, for a few joint actions taken from the input */
  {
    uint32_t count = lg_joint_count(s), k;
    uint32_t h = 2166136261u;
    for (size_t b = 0; b < size; b++)
      h = (h ^ data[b]) * 16777619u;
    for (k = 0; k < 4; k++) {
      uint8_t levels[LG_MAX_MOTES];
      lg_outcome_t out;
      int64_t sum = 0;
      uint32_t index = k == 0 ? 0 : k == 1 ? count - 1 : (h = h * 1103515245u + 12345u) % count;
      lg_joint_levels(s, index, levels);
      FUZZ_CHECK(lg_joint_index(s, levels) == index, "joint index %u does not round-trip", index);
      lg_room_eval(s, levels, &out);
      for (i = 0; i < n; i++)
        sum += out.local[i];
      FUZZ_CHECK(sum == out.global, "local rewards sum to %lld, global is %d (joint %u)",
                 (long long)sum, (int)out.global, index);
      FUZZ_CHECK(out.dark + out.lit_once + out.overlit == s->rows * s->cols, "cells do not add up");
    }
  }
  for (i = 0; i < n; i++) {
    uint8_t nb = lg_neighbours(s, (uint8_t)i);
    FUZZ_CHECK(!(nb & (1u << i)) && (nb >> n) == 0, "neighbours of %d: 0x%02x", i, nb);
    for (j = 0; j < n; j++)
      FUZZ_CHECK(((nb >> j) & 1) == ((lg_neighbours(s, (uint8_t)j) >> i) & 1), "graph not symmetric");
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char *text = malloc(size + 1);
  char err[512], small_err_cap;
  lg_setting_t s, poison, s2;
  int rc, rc2;

  memcpy(text, data, size);
  text[size] = '\0';
  memset(&poison, 0xA5, sizeof poison);

  s = poison;
  memset(err, 'x', sizeof err);
  rc = lg_setting_parse(text, PATH_LABEL, &s, err, sizeof err);
  FUZZ_CHECK(rc == 0 || rc == -1, "returned %d", rc);
  if (rc == 0) {
    FUZZ_CHECK(err[0] == '\0', "success with a message: %s", err);
    check_setting(&s, data, size);
  } else {
    FUZZ_CHECK(memcmp(&s, &poison, sizeof s) == 0, "*s changed on failure");
    check_message(err, sizeof err, PATH_LABEL);
  }

  /* The same with no room for a message, and with a small exact buffer. */
  s2 = poison;
  rc2 = lg_setting_parse(text, PATH_LABEL, &s2, NULL, 0);
  FUZZ_CHECK(rc2 == rc, "err = NULL changed the result: %d vs %d", rc2, rc);
  FUZZ_CHECK(memcmp(&s2, &s, sizeof s) == 0, "err = NULL changed the setting");
  small_err_cap = (char)(1 + (size ? data[0] % 40 : 0));
  {
    size_t cap = (size_t)small_err_cap;
    char *small = malloc(cap);
    s2 = poison;
    rc2 = lg_setting_parse(text, PATH_LABEL, &s2, small, cap);
    FUZZ_CHECK(rc2 == rc, "a %zu-byte err changed the result", cap);
    FUZZ_CHECK(memchr(small, '\0', cap) != NULL, "a %zu-byte err is not NUL-terminated", cap);
    FUZZ_CHECK(rc == 0 ? small[0] == '\0' : strncmp(small, err, strlen(small)) == 0 &&
               strlen(small) == (strlen(err) < cap - 1 ? strlen(err) : cap - 1),
               "a %zu-byte err holds '%s', not a prefix of '%s'", cap, small, err);
    free(small);
  }

  /* Through a file: the same answer for the same bytes. */
  if (!memchr(data, '\0', size)) {
    char err2[512];
    if (memfd < 0) {
      memfd = memfd_create("fuzz-setting", 0);
      FUZZ_CHECK(memfd >= 0, "memfd_create failed");
      snprintf(memfd_path, sizeof memfd_path, "/proc/self/fd/%d", memfd);
    }
    FUZZ_CHECK(ftruncate(memfd, 0) == 0 && pwrite(memfd, data, size, 0) == (ssize_t)size,
               "cannot write the temporary file");
    s2 = poison;
    rc2 = lg_setting_load(memfd_path, &s2, err2, sizeof err2);
    FUZZ_CHECK(rc2 == rc, "load returned %d, parse %d (%s | %s)", rc2, rc, err2, err);
    FUZZ_CHECK(memcmp(&s2, &s, sizeof s) == 0, "load and parse read different settings");
    if (rc) {
      /* the messages differ only in the path they name */
      const char *a = err + strlen(PATH_LABEL), *b = err2 + strlen(memfd_path);
      check_message(err2, sizeof err2, memfd_path);
      FUZZ_CHECK(strcmp(a, b) == 0, "load says '%s', parse '%s'", err2, err);
    }
  }
  free(text);
  return 0;
}
