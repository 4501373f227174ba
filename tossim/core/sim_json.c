#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim_json.h"

void sim_json_begin(sim_json_t *j, FILE *f)
{
  j->f = f;
  j->depth = 0;
  j->started[0] = 0;
  j->closer[0] = '}';
  fputc('{', f);
}

void sim_json_end(sim_json_t *j)
{
  while (j->depth > 0)
    sim_json_close(j);
  fputs("}\n", j->f);
}

static void put_string(FILE *f, const char *s)
{
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\')
      fprintf(f, "\\%c", *p);
    else if (*p == '\n')
      fputs("\\n", f);
    else if (*p == '\t')
      fputs("\\t", f);
    else if (*p < 0x20 || *p == 0x7f)
      fprintf(f, "\\u%04x", *p);
    else
      fputc(*p, f);      /* UTF-8 passes as it is */
  }
  fputc('"', f);
}

static void item(sim_json_t *j, const char *key)
{
  if (j->started[j->depth])
    fputc(',', j->f);
  j->started[j->depth] = 1;
  if (key) {
    put_string(j->f, key);
    fputc(':', j->f);
  }
}

static void open_nested(sim_json_t *j, const char *key, char opener, char closer)
{
  if (j->depth + 1 >= SIM_JSON_MAX_DEPTH) {
    fprintf(stderr, "sim_json: nested deeper than %d\n", SIM_JSON_MAX_DEPTH);
    abort();
  }
  item(j, key);
  fputc(opener, j->f);
  j->depth++;
  j->started[j->depth] = 0;
  j->closer[j->depth] = closer;
}

void sim_json_object(sim_json_t *j, const char *key) { open_nested(j, key, '{', '}'); }
void sim_json_array(sim_json_t *j, const char *key) { open_nested(j, key, '[', ']'); }

void sim_json_close(sim_json_t *j)
{
  if (j->depth > 0)
    fputc(j->closer[j->depth--], j->f);
}

void sim_json_string(sim_json_t *j, const char *key, const char *s)
{
  item(j, key);
  if (s)
    put_string(j->f, s);
  else
    fputs("null", j->f);
}

void sim_json_int(sim_json_t *j, const char *key, long long v)
{
  item(j, key);
  fprintf(j->f, "%lld", v);
}

void sim_json_uint(sim_json_t *j, const char *key, unsigned long long v)
{
  item(j, key);
  fprintf(j->f, "%llu", v);
}

void sim_json_number(sim_json_t *j, const char *key, const char *format, double v)
{
  item(j, key);
  if (isfinite(v))
    fprintf(j->f, format, v);
  else
    fputs("null", j->f);
}

void sim_json_null(sim_json_t *j, const char *key)
{
  item(j, key);
  fputs("null", j->f);
}
