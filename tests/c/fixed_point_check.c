/* Host driver for tests/test_fixed_point.py: runs the lib/drl fixed-point
 * helpers on numbers given on the command line (or stdin) and prints the
 * results as lines of integers, so that Python can hold them against exact or
 * double-precision references. Build: gcc -std=c99 -I lib/drl ...
 *
 * Each subcommand is documented at its case below; random numbers come from a
 * seeded xorshift32 so every run is reproducible.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "FixedPoint.h"
#include "Exploration.h"
#include "Schedule.h"

static uint32_t rng_state;

static void rng_seed(uint32_t s)
{
  rng_state = s ? s : 0x9E3779B9u;
}

static uint16_t rng16(void)
{
  uint32_t x = rng_state;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  rng_state = x;
  return (uint16_t)(x >> 16); /* the high half is the better-mixed one */
}

static int64_t num(const char *s)
{
  char *end;
  long long v = strtoll(s, &end, 0);
  if (*s == '\0' || *end != '\0') {
    fprintf(stderr, "not a number: %s\n", s);
    exit(2);
  }
  return (int64_t)v;
}

static void need(int argc, int n, const char *usage)
{
  if (argc < n) {
    fprintf(stderr, "usage: %s\n", usage);
    exit(2);
  }
}

#define MAX_N 64

static uint8_t read_values(int argc, char **argv, int first, int16_t *v)
{
  int i, n = argc - first;
  if (n < 1 || n > MAX_N) {
    fprintf(stderr, "need 1 .. %d values\n", MAX_N);
    exit(2);
  }
  for (i = 0; i < n; i++)
    v[i] = (int16_t)num(argv[first + i]);
  return (uint8_t)n;
}

int main(int argc, char **argv)
{
  const char *cmd;
  int i;
  int16_t v[MAX_N];
  uint8_t n;

  need(argc, 2, "fixed_point_check SUBCOMMAND ARGS...");
  cmd = argv[1];

  if (!strcmp(cmd, "sat16")) { /* sat16 X...: fix_sat16(X) */
    for (i = 2; i < argc; i++)
      printf("%d\n", fix_sat16((int32_t)num(argv[i])));
  } else if (!strcmp(cmd, "add32")) { /* add32 A B [A B ...]: fix_add32_sat */
    for (i = 2; i + 1 < argc; i += 2)
      printf("%" PRId32 "\n", fix_add32_sat((int32_t)num(argv[i]), (int32_t)num(argv[i + 1])));
  } else if (!strcmp(cmd, "round") || !strcmp(cmd, "floor")) { /* round|floor K X... */
    uint8_t k;
    need(argc, 3, "round|floor K X...");
    k = (uint8_t)num(argv[2]);
    for (i = 3; i < argc; i++) {
      int32_t x = (int32_t)num(argv[i]);
      printf("%" PRId32 "\n", cmd[0] == 'r' ? fix_rshift_round(x, k) : fix_rshift_floor(x, k));
    }
  } else if (!strcmp(cmd, "mulq16") || !strcmp(cmd, "mulq16f")) { /* mulq16[f] G16 X... */
    uint16_t g;
    need(argc, 3, "mulq16[f] G16 X...");
    g = (uint16_t)num(argv[2]);
    for (i = 3; i < argc; i++) {
      int32_t x = (int32_t)num(argv[i]);
      printf("%" PRId32 "\n", cmd[6] == 'f' ? fix_mul_q16_floor(x, g) : fix_mul_q16(x, g));
    }
  } else if (!strcmp(cmd, "fromint")) { /* fromint FRAC R...: fix_from_int */
    int8_t frac;
    need(argc, 3, "fromint FRAC R...");
    frac = (int8_t)num(argv[2]);
    for (i = 3; i < argc; i++)
      printf("%d\n", fix_from_int((int32_t)num(argv[i]), frac));
  } else if (!strcmp(cmd, "qupd")) {
    /* qupd < lines "q reward max_next gamma16 alpha_shift [rand16]": one
     * fix_q_update per line, or fix_q_update_stochastic when rand16 is given. */
    char line[256];
    while (fgets(line, sizeof line, stdin)) {
      long q, r, mn, g, k, u;
      int got = sscanf(line, "%ld %ld %ld %ld %ld %ld", &q, &r, &mn, &g, &k, &u);
      if (got == 5)
        printf("%d\n", fix_q_update((int16_t)q, (int16_t)r, (int16_t)mn, (uint16_t)g, (uint8_t)k));
      else if (got == 6)
        printf("%d\n", fix_q_update_stochastic((int16_t)q, (int16_t)r, (int16_t)mn, (uint16_t)g,
                                               (uint8_t)k, (uint16_t)u));
    }
  } else if (!strcmp(cmd, "qseq")) {
    /* qseq STATES ACTIONS GAMMA16 ALPHA_SHIFT FRAC < lines "s a r s2": a Q-table
     * starting at 0, r an integer reward turned into Q(15-F).F by fix_from_int
     * (r, FRAC), s2 < 0 for a terminal step (max_next = 0); prints Q[s][a]
     * after each update. */
    static int16_t qt[16][MAX_N];
    int ns, na;
    uint16_t g;
    uint8_t k;
    int8_t frac;
    char line[256];
    need(argc, 7, "qseq STATES ACTIONS GAMMA16 ALPHA_SHIFT FRAC");
    ns = (int)num(argv[2]);
    na = (int)num(argv[3]);
    g = (uint16_t)num(argv[4]);
    k = (uint8_t)num(argv[5]);
    frac = (int8_t)num(argv[6]);
    if (ns < 1 || ns > 16 || na < 1 || na > MAX_N)
      return 2;
    while (fgets(line, sizeof line, stdin)) {
      int s, a, s2;
      long r;
      int16_t mn;
      if (sscanf(line, "%d %d %ld %d", &s, &a, &r, &s2) != 4)
        continue;
      if (s < 0 || s >= ns || a < 0 || a >= na || s2 >= ns)
        return 2;
      mn = s2 < 0 ? 0 : fix_max(qt[s2], (uint8_t)na);
      qt[s][a] = fix_q_update(qt[s][a], fix_from_int((int32_t)r, frac), mn, g, k);
      printf("%d\n", qt[s][a]);
    }
  } else if (!strcmp(cmd, "qconv")) {
    /* qconv Q0 TARGET ALPHA_SHIFT STEPS SEED: drives one entry towards a fixed
     * target (reward TARGET, gamma 0) with both updates; prints the
     * deterministic entry at the end, then the stochastic one's mean over the
     * second half of the run times 1000 (rounded down). */
    int16_t qd, qs, target;
    uint8_t k;
    long steps, t;
    int64_t acc = 0;
    need(argc, 7, "qconv Q0 TARGET ALPHA_SHIFT STEPS SEED");
    qd = qs = (int16_t)num(argv[2]);
    target = (int16_t)num(argv[3]);
    k = (uint8_t)num(argv[4]);
    steps = (long)num(argv[5]);
    rng_seed((uint32_t)num(argv[6]));
    for (t = 0; t < steps; t++) {
      qd = fix_q_update(qd, target, 0, 0, k);
      qs = fix_q_update_stochastic(qs, target, 0, 0, k, rng16());
      if (t >= steps / 2)
        acc += qs;
    }
    printf("%d\n%" PRId64 "\n", qd, acc * 1000 / (steps - steps / 2));
  } else if (!strcmp(cmd, "argmax")) { /* argmax TIE_OFFSET V...: fix_argmax */
    need(argc, 4, "argmax TIE_OFFSET V...");
    n = read_values(argc, argv, 3, v);
    printf("%d\n", fix_argmax(v, n, (uint8_t)num(argv[2])));
  } else if (!strcmp(cmd, "max")) { /* max V...: fix_max */
    n = read_values(argc, argv, 2, v);
    printf("%d\n", fix_max(v, n));
  } else if (!strcmp(cmd, "eps")) {
    /* eps EPS16 TIE_OFFSET SAMPLES SEED V...: counts of drl_epsilon_greedy */
    long counts[MAX_N] = {0}, samples, t;
    uint16_t eps;
    uint8_t off;
    need(argc, 7, "eps EPS16 TIE_OFFSET SAMPLES SEED V...");
    eps = (uint16_t)num(argv[2]);
    off = (uint8_t)num(argv[3]);
    samples = (long)num(argv[4]);
    rng_seed((uint32_t)num(argv[5]));
    n = read_values(argc, argv, 6, v);
    for (t = 0; t < samples; t++) {
      uint16_t r1 = rng16(), r2 = rng16();
      counts[drl_epsilon_greedy(v, n, eps, r1, r2, off)]++;
    }
    for (i = 0; i < n; i++)
      printf("%ld\n", counts[i]);
  } else if (!strcmp(cmd, "table")) { /* table: drl_exp_neg(0 .. SIZE-1) */
    for (i = 0; i < DRL_EXP_NEG_SIZE; i++)
      printf("%u\n", drl_exp_neg((uint16_t)i));
  } else if (!strcmp(cmd, "bweights")) {
    /* bweights T V...: temperature inv cutoff, then the weights, then their sum */
    drl_boltzmann_t b;
    uint16_t w[MAX_N];
    uint32_t sum;
    need(argc, 4, "bweights T V...");
    drl_boltzmann_set_temperature(&b, (uint32_t)num(argv[2]));
    n = read_values(argc, argv, 3, v);
    sum = drl_boltzmann_weights(&b, v, n, w);
    printf("%" PRIu32 "\n%" PRIu32 "\n%" PRIu32 "\n", b.temperature, b.inv, b.cutoff);
    for (i = 0; i < n; i++)
      printf("%u\n", w[i]);
    printf("%" PRIu32 "\n", sum);
  } else if (!strcmp(cmd, "bsweep")) {
    /* bsweep T: drl_boltzmann_weight for every difference 0 .. 65535 */
    drl_boltzmann_t b;
    long d;
    need(argc, 3, "bsweep T");
    drl_boltzmann_set_temperature(&b, (uint32_t)num(argv[2]));
    for (d = 0; d <= 65535; d++)
      printf("%u\n", drl_boltzmann_weight(&b, (uint16_t)d));
  } else if (!strcmp(cmd, "boltz")) {
    /* boltz T SAMPLES SEED V...: counts of drl_boltzmann_pick */
    drl_boltzmann_t b;
    long counts[MAX_N] = {0}, samples, t;
    need(argc, 6, "boltz T SAMPLES SEED V...");
    drl_boltzmann_set_temperature(&b, (uint32_t)num(argv[2]));
    samples = (long)num(argv[3]);
    rng_seed((uint32_t)num(argv[4]));
    n = read_values(argc, argv, 5, v);
    for (t = 0; t < samples; t++)
      counts[drl_boltzmann_pick(&b, v, n, rng16())]++;
    for (i = 0; i < n; i++)
      printf("%ld\n", counts[i]);
  } else if (!strcmp(cmd, "sample")) {
    /* sample RAND16 W...: drl_sample_weighted for one given random number */
    uint16_t w[MAX_N];
    int m = argc - 3;
    need(argc, 4, "sample RAND16 W...");
    if (m > MAX_N)
      return 2;
    for (i = 0; i < m; i++)
      w[i] = (uint16_t)num(argv[3 + i]);
    printf("%d\n", drl_sample_weighted(w, (uint8_t)m, (uint16_t)num(argv[2])));
  } else if (!strcmp(cmd, "decay")) {
    /* decay 16|32 D STEPS EVERY [START FLOOR]: "t e" every EVERY steps from t = 0,
     * with drl_decay_value(START, FLOOR) as a third column when given. */
    drl_decay_t d;
    long steps, every, t;
    int with_value = argc >= 8;
    uint32_t start = 0, floor_value = 0;
    need(argc, 6, "decay 16|32 D STEPS EVERY [START FLOOR]");
    if (num(argv[2]) == 16)
      drl_decay_init(&d, (uint16_t)num(argv[3]));
    else
      drl_decay_init32(&d, (uint32_t)num(argv[3]));
    steps = (long)num(argv[4]);
    every = (long)num(argv[5]);
    if (with_value) {
      start = (uint32_t)num(argv[6]);
      floor_value = (uint32_t)num(argv[7]);
    }
    for (t = 0;; t++) {
      if (t % every == 0) {
        printf("%ld %" PRIu32, t, d.e);
        if (with_value)
          printf(" %" PRIu32, drl_decay_value(&d, start, floor_value));
        printf("\n");
      }
      if (t == steps)
        break;
      drl_decay_step(&d);
    }
  } else if (!strcmp(cmd, "fmqtemp")) {
    /* fmqtemp D16 MAX_TEMP FRAC STEPS: drl_fmq_temperature after 0 .. STEPS plays */
    drl_decay_t d;
    long steps, t;
    uint16_t max_temp;
    uint8_t frac;
    need(argc, 6, "fmqtemp D16 MAX_TEMP FRAC STEPS");
    drl_decay_init(&d, (uint16_t)num(argv[2]));
    max_temp = (uint16_t)num(argv[3]);
    frac = (uint8_t)num(argv[4]);
    steps = (long)num(argv[5]);
    for (t = 0; t <= steps; t++) {
      printf("%" PRIu32 "\n", drl_fmq_temperature(&d, max_temp, frac));
      drl_decay_step(&d);
    }
  } else if (!strcmp(cmd, "mulq24")) { /* mulq24 A E [A E ...]: drl_mul_q24 */
    for (i = 2; i + 1 < argc; i += 2)
      printf("%" PRIu32 "\n", drl_mul_q24((uint32_t)num(argv[i]), (uint32_t)num(argv[i + 1])));
  } else {
    fprintf(stderr, "unknown subcommand %s\n", cmd);
    return 2;
  }
  return 0;
}
