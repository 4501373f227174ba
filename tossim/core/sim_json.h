#ifndef SIM_JSON_H
#define SIM_JSON_H

/* A small JSON writer for simapp --json: one object, written as it goes.
 * Keys are given for members of an object and NULL for elements of an
 * array. A number that is not finite (the CPU's energy without a charge
 * table) is written as null, which JSON has and NaN is not. */

#include <stdint.h>
#include <stdio.h>

#define SIM_JSON_MAX_DEPTH 8

typedef struct {
  FILE *f;
  int depth;
  uint8_t started[SIM_JSON_MAX_DEPTH]; /* an item written at this depth: the next needs a comma */
  char closer[SIM_JSON_MAX_DEPTH];
} sim_json_t;

void sim_json_begin(sim_json_t *j, FILE *f);   /* opens the top object */
void sim_json_end(sim_json_t *j);              /* closes it, and a line */
void sim_json_object(sim_json_t *j, const char *key);
void sim_json_array(sim_json_t *j, const char *key);
void sim_json_close(sim_json_t *j);            /* the innermost object or array */
void sim_json_string(sim_json_t *j, const char *key, const char *s);   /* NULL: null */
void sim_json_int(sim_json_t *j, const char *key, long long v);
void sim_json_uint(sim_json_t *j, const char *key, unsigned long long v);
/* `format` is the text output's printf format for the figure (e.g. "%.6f"),
 * so that both say the same number. */
void sim_json_number(sim_json_t *j, const char *key, const char *format, double v);
void sim_json_null(sim_json_t *j, const char *key);

#endif
