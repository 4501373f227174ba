/* lightgrid-gen SETTING.conf [-o OUT.h]
 *
 * Loads a setting with the library's loader and writes the constants the
 * firmware needs as a C header (to OUT.h, or to standard output). The output
 * depends only on the setting and on the path as given, so it is the same on
 * every run. Exit status: 0 done, 1 the setting or the output failed, 2 usage. */

#include <stdio.h>
#include <string.h>

#include "../lightgrid.h"

static void usage(void)
{
  fprintf(stderr, "usage: lightgrid-gen SETTING.conf [-o OUT.h]\n");
}

static int popcount8(uint8_t m)
{
  int n = 0;
  for (; m; m &= (uint8_t)(m - 1))
    n++;
  return n;
}

/* A C string literal's contents, for a name the loader has checked to be
 * printable ASCII. */
static void put_string(FILE *f, const char *text)
{
  for (; *text; text++) {
    if (*text == '"' || *text == '\\')
      fputc('\\', f);
    fputc(*text, f);
  }
}

static void put_comment_text(FILE *f, const char *text)
{
  /* a path holding the end of a comment must not end ours */
  for (; *text; text++) {
    fputc(*text, f);
    if (text[0] == '*' && text[1] == '/')
      fputc(' ', f);
  }
}

static void put_int_define(FILE *f, const char *name, int32_t v)
{
  if (v < 0)
    fprintf(f, "#define %s (%ld)\n", name, (long)v);
  else
    fprintf(f, "#define %s %ld\n", name, (long)v);
}

/* FNV-1a over the fields that define the room's rewards, in a fixed order
 * (not the name): two images agree on the setting when their tags agree. */
static uint16_t setting_tag(const lg_setting_t *s)
{
  uint32_t h = 2166136261u;
  int32_t v[3 + 2 * LG_MAX_MOTES + LG_LEVELS * 2 + 3 + LG_MAX_MOTES];
  size_t n = 0, i;
  v[n++] = s->rows;
  v[n++] = s->cols;
  v[n++] = s->motes;
  for (i = 0; i < s->motes; i++) {
    v[n++] = s->row[i];
    v[n++] = s->col[i];
  }
  for (i = 0; i < LG_LEVELS; i++) {
    v[n++] = s->radius[i];
    v[n++] = s->cost[i];
  }
  v[n++] = s->lit_once;
  v[n++] = s->overlit;
  v[n++] = s->dark;
  for (i = 0; i < s->motes; i++)
    v[n++] = s->stochastic[i];
  for (i = 0; i < n; i++)
    for (int b = 0; b < 4; b++) {
      h ^= (uint8_t)((uint32_t)v[i] >> (8 * b));
      h *= 16777619u;
    }
  return (uint16_t)(h ^ (h >> 16));
}

static void put_array(FILE *f, const char *field, const uint8_t *a, int n)
{
  fprintf(f, "  .%s = {", field);
  for (int i = 0; i < n; i++)
    fprintf(f, "%s %u", i ? "," : "", a[i]);
  fprintf(f, " }, \\\n");
}

/* The whole setting as an lg_setting_t initializer, for a room node that
 * evaluates the room itself. */
static void write_initializer(FILE *f, const lg_setting_t *s)
{
  fprintf(f, "/* The setting itself (lightgrid.h's lg_setting_t), for the room node. */\n");
  fprintf(f, "#define LG_SETTING_INIT { \\\n  .name = LG_SETTING_NAME, .rows = %u, .cols = %u, .motes = %u, \\\n",
          s->rows, s->cols, s->motes);
  put_array(f, "row", s->row, s->motes);
  put_array(f, "col", s->col, s->motes);
  put_array(f, "radius", s->radius, LG_LEVELS);
  fprintf(f, "  .lit_once = %ld, .overlit = %ld, .dark = %ld, \\\n", (long)s->lit_once,
          (long)s->overlit, (long)s->dark);
  fprintf(f, "  .cost = { %ld, %ld, %ld }, \\\n", (long)s->cost[0], (long)s->cost[1], (long)s->cost[2]);
  fprintf(f, "  .stochastic = {");
  for (int i = 0; i < s->motes; i++)
    fprintf(f, "%s %u", i ? "," : "", s->stochastic[i]);
  fprintf(f, " } }\n");
  {
    /* The optimal set, computed here: evaluating 3^n joint actions takes a
     * Mica2 seconds. */
    uint32_t joints = lg_joint_count(s), j;
    uint8_t levels[LG_MAX_MOTES], bits[(6561 + 7) / 8] = { 0 };
    lg_outcome_t out;
    int32_t best = INT32_MIN;
    for (j = 0; j < joints; j++) {
      lg_joint_levels(s, j, levels);
      lg_room_eval(s, levels, &out);
      if (out.global > best)
        best = out.global;
    }
    for (j = 0; j < joints; j++) {
      lg_joint_levels(s, j, levels);
      lg_room_eval(s, levels, &out);
      if (out.global == best)
        bits[j / 8] |= (uint8_t)(1u << (j % 8));
    }
    fprintf(f, "/* The optimal joint actions: bit j %% 8 of byte j / 8 for joint index j. */\n");
    fprintf(f, "#define LG_SETTING_OPTIMAL_BYTES %u\n", (unsigned)((joints + 7) / 8));
    fprintf(f, "#define LG_SETTING_OPTIMAL {");
    for (j = 0; j < (joints + 7) / 8; j++)
      fprintf(f, "%s%s0x%02x", j ? "," : "", j % 12 == 11 ? " \\\n  " : " ", bits[j]);
    fprintf(f, " }\n");
  }
  fprintf(f, "/* A 16-bit digest of the setting (not its name): the room node's beacon\n"
             " * carries it, so a mote built for another setting notices. */\n");
  fprintf(f, "#define LG_SETTING_TAG 0x%04x\n\n", setting_tag(s));
}

/* The learners carry a reward as reward x 256 in an int32 (lib/drl: the
 * local reward, the global one for GR, a mote's own plus its neighbours'
 * weighted shares for DR), so no such sum may pass INT32_MAX / 256. A
 * setting whose rewards could is refused here, before any learner is built
 * on it, naming the bound it breaks. */
#define REWARD_LIMIT (INT32_MAX / 256)

static int rewards_fit(const char *source, const lg_setting_t *s)
{
  int32_t lmin, lmax, gmin, gmax;
  int64_t local, neighbourhood;
  uint8_t i, most = 0;
  struct { const char *name; int64_t value; } bounds[4];

  lg_reward_bounds(s, &lmin, &lmax, &gmin, &gmax);
  for (i = 0; i < s->motes; i++)
    if (popcount8(lg_neighbours(s, i)) > most)
      most = (uint8_t)popcount8(lg_neighbours(s, i));
  local = -(int64_t)lmin > lmax ? -(int64_t)lmin : lmax;
  neighbourhood = local * (1 + most);
  bounds[0].name = "the global reward's minimum";
  bounds[0].value = gmin;
  bounds[1].name = "the global reward's maximum";
  bounds[1].value = gmax;
  bounds[2].name = "a local reward";
  bounds[2].value = local;
  bounds[3].name = "a mote's local reward with its neighbours' (the largest neighbourhood)";
  bounds[3].value = neighbourhood;
  for (i = 0; i < 4; i++)
    if (bounds[i].value > REWARD_LIMIT || bounds[i].value < -(int64_t)REWARD_LIMIT) {
      fprintf(stderr, "lightgrid-gen: %s: %s reaches %lld, beyond the learners' fixed-point range: "
              "they carry rewards x 256 in 32 bits, so every reward must stay within +-%ld "
              "(scale the setting's rewards and costs down)\n",
              source, bounds[i].name, (long long)bounds[i].value, (long)REWARD_LIMIT);
      return 0;
    }
  return 1;
}

static void write_header(FILE *f, const char *source, const lg_setting_t *s)
{
  int32_t lmin, lmax, gmin, gmax;
  uint8_t i;

  lg_reward_bounds(s, &lmin, &lmax, &gmin, &gmax);

  fprintf(f, "/* Generated by lightgrid-gen from ");
  put_comment_text(f, source);
  fprintf(f, "; do not edit. */\n");
  fprintf(f, "#ifndef LIGHTGRID_SETTING_H\n#define LIGHTGRID_SETTING_H\n\n");

  fprintf(f, "#define LG_SETTING_NAME \"");
  put_string(f, s->name);
  fprintf(f, "\"\n");
  fprintf(f, "#define LG_SETTING_MOTES %d\n\n", s->motes);

  fprintf(f, "/* Coordination graph: bit j of entry i is set when mote j+1's level-2\n"
             " * square can overlap mote i+1's (as lg_neighbours). */\n");
  fprintf(f, "#define LG_SETTING_NEIGHBOURS {");
  for (i = 0; i < s->motes; i++)
    fprintf(f, "%s 0x%02x", i ? "," : "", lg_neighbours(s, i));
  fprintf(f, " }\n");
  fprintf(f, "#define LG_SETTING_NEIGHBOUR_COUNT {");
  for (i = 0; i < s->motes; i++)
    fprintf(f, "%s %d", i ? "," : "", popcount8(lg_neighbours(s, i)));
  fprintf(f, " }\n\n");

  fprintf(f, "/* Extremes over all joint actions (of any mote's local reward, and of R). */\n");
  put_int_define(f, "LG_SETTING_LOCAL_REWARD_MIN", lmin);
  put_int_define(f, "LG_SETTING_LOCAL_REWARD_MAX", lmax);
  put_int_define(f, "LG_SETTING_GLOBAL_REWARD_MIN", gmin);
  put_int_define(f, "LG_SETTING_GLOBAL_REWARD_MAX", gmax);
  fprintf(f, "\n");
  write_initializer(f, s);
  fprintf(f, "#endif\n");
}

int main(int argc, char **argv)
{
  const char *source = NULL, *out = NULL;
  char err[512];
  lg_setting_t s;
  FILE *f;
  int a;

  for (a = 1; a < argc; a++) {
    if (strcmp(argv[a], "-o") == 0) {
      if (++a >= argc || out) {
        usage();
        return 2;
      }
      out = argv[a];
    } else if (strcmp(argv[a], "-h") == 0 || strcmp(argv[a], "--help") == 0) {
      usage();
      return 0;
    } else if (argv[a][0] == '-' || source) {
      usage();
      return 2;
    } else {
      source = argv[a];
    }
  }
  if (!source) {
    usage();
    return 2;
  }

  if (lg_setting_load(source, &s, err, sizeof err) < 0) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }

  if (!rewards_fit(source, &s))
    return 1;

  f = out ? fopen(out, "w") : stdout;
  if (!f) {
    perror(out);
    return 1;
  }
  write_header(f, source, &s);
  if (fflush(f) != 0 || ferror(f) || (out && fclose(f) != 0)) {
    fprintf(stderr, "lightgrid-gen: error writing %s\n", out ? out : "standard output");
    if (out)
      remove(out);
    return 1;
  }
  return 0;
}
