#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "game.h"

static int fail(char *err, size_t errlen, const char *path, int line, const char *key,
                const char *value, const char *what)
{
  if (err && errlen) {
    if (line)
      snprintf(err, errlen, "%s:%d: %s: '%s': %s", path, line, key, value, what);
    else
      snprintf(err, errlen, "%s: %s", path, what);
  }
  return -1;
}

static char *trim(char *s)
{
  char *e;
  while (isspace((unsigned char)*s))
    s++;
  e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1]))
    *--e = '\0';
  return s;
}

static int whole(const char *s, long lo, long hi, long *out)
{
  char *end;
  long v;
  errno = 0;
  v = strtol(s, &end, 10);
  if (errno || end == s || *end || v < lo || v > hi)
    return -1;
  *out = v;
  return 0;
}

uint32_t game_joint_count(const game_t *g)
{
  uint32_t n = 1;
  for (int i = 0; i < g->agents; i++)
    n *= g->actions;
  return n;
}

uint32_t game_joint_index(const game_t *g, const uint8_t *actions)
{
  uint32_t j = 0;
  for (int i = 0; i < g->agents; i++)
    j = j * g->actions + actions[i];
  return j;
}

void game_joint_string(const game_t *g, const uint8_t *actions, char *buf)
{
  for (int i = 0; i < g->agents; i++)
    buf[i] = (char)('0' + actions[i]);
  buf[g->agents] = '\0';
}

int32_t game_mean2(const game_t *g, uint32_t joint)
{
  return g->payoff[joint][0] + g->payoff[joint][1];
}

int32_t game_play(const game_t *g, uint32_t joint, uint64_t *rng)
{
  uint64_t z;
  if (g->payoff[joint][0] == g->payoff[joint][1])
    return g->payoff[joint][0];
  z = (*rng += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return g->payoff[joint][z >> 63];
}

void game_bounds(const game_t *g, int32_t *min, int32_t *max)
{
  uint32_t n = game_joint_count(g);
  *min = *max = g->payoff[0][0];
  for (uint32_t j = 0; j < n; j++)
    for (int k = 0; k < 2; k++) {
      if (g->payoff[j][k] < *min)
        *min = g->payoff[j][k];
      if (g->payoff[j][k] > *max)
        *max = g->payoff[j][k];
    }
}

int game_load(const char *path, game_t *out, char *err, size_t errlen)
{
  FILE *f = fopen(path, "r");
  char line[256];
  int lineno = 0, name_line = 0, agents_line = 0, actions_line = 0;
  int given[GAME_MAX_JOINT] = { 0 };
  game_t g;
  long v;
  if (!f) {
    if (err && errlen)
      snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return -1;
  }
  memset(&g, 0, sizeof g);
  while (fgets(line, sizeof line, f)) {
    char *hash = strchr(line, '#'), *eq, *key, *value;
    lineno++;
    /* A longer line is refused, not split: its tail would read as a line of its own. */
    if (strlen(line) == sizeof line - 1 && line[sizeof line - 2] != '\n' && ungetc(getc(f), f) != EOF) {
      fclose(f);
      strcpy(line + 20, "...");
      return fail(err, errlen, path, lineno, "line", line, "longer than 254 characters");
    }
    if (hash)
      *hash = '\0';
    key = trim(line);
    if (!*key)
      continue;
    eq = strchr(key, '=');
    if (!eq) {
      fclose(f);
      return fail(err, errlen, path, lineno, key, "", "not a 'key = value' line");
    }
    *eq = '\0';
    value = trim(eq + 1);
    key = trim(key);
    if (strcmp(key, "name") == 0) {
      snprintf(g.name, sizeof g.name, "%s", value);
      name_line = lineno;
    } else if (strcmp(key, "agents") == 0) {
      if (agents_line || whole(value, 1, GAME_MAX_AGENTS, &v)) {
        fclose(f);
        return fail(err, errlen, path, lineno, key, value,
                    agents_line ? "given twice" : "not a whole number of agents from 1 to 4");
      }
      g.agents = (uint8_t)v;
      agents_line = lineno;
    } else if (strcmp(key, "actions") == 0) {
      if (actions_line || whole(value, 2, GAME_MAX_ACTIONS, &v)) {
        fclose(f);
        return fail(err, errlen, path, lineno, key, value,
                    actions_line ? "given twice" : "not a whole number of actions from 2 to 3");
      }
      g.actions = (uint8_t)v;
      actions_line = lineno;
    } else if (strncmp(key, "payoff.", 7) == 0) {
      const char *joint = key + 7;
      uint8_t actions[GAME_MAX_AGENTS];
      char *second, *end;
      long a, b;
      uint32_t j;
      if (!agents_line || !actions_line) {
        fclose(f);
        return fail(err, errlen, path, lineno, key, value, "payoffs come after 'agents' and 'actions'");
      }
      if ((int)strlen(joint) != g.agents) {
        fclose(f);
        return fail(err, errlen, path, lineno, key, value, "the joint action needs one digit per agent");
      }
      for (int i = 0; i < g.agents; i++) {
        if (joint[i] < '0' || joint[i] >= '0' + g.actions) {
          fclose(f);
          return fail(err, errlen, path, lineno, key, value, "an action in the joint action is out of range");
        }
        actions[i] = (uint8_t)(joint[i] - '0');
      }
      j = game_joint_index(&g, actions);
      errno = 0;
      a = strtol(value, &second, 10);
      if (errno || second == value || labs(a) > 1000000) {
        fclose(f);
        return fail(err, errlen, path, lineno, key, value, "payoffs are whole numbers within +-1000000");
      }
      b = a;
      if (*second) {
        errno = 0;
        b = strtol(second, &end, 10);
        if (errno || end == second || *trim(end) || labs(b) > 1000000) {
          fclose(f);
          return fail(err, errlen, path, lineno, key, value,
                      "give one payoff, or two drawn with probability 1/2 each, as whole numbers");
        }
      }
      if (given[j]) {
        fclose(f);
        return fail(err, errlen, path, lineno, key, value, "given twice");
      }
      given[j] = lineno;
      g.payoff[j][0] = (int32_t)a;
      g.payoff[j][1] = (int32_t)b;
    } else {
      fclose(f);
      return fail(err, errlen, path, lineno, key, value, "unknown key (known: name, agents, actions, payoff.<joint>)");
    }
  }
  fclose(f);
  if (!agents_line || !actions_line)
    return fail(err, errlen, path, 0, "", "", !agents_line ? "missing key 'agents'" : "missing key 'actions'");
  for (uint32_t j = 0; j < game_joint_count(&g); j++)
    if (!given[j]) {
      uint8_t actions[GAME_MAX_AGENTS];
      char joint[GAME_MAX_AGENTS + 1], what[64];
      uint32_t x = j;
      for (int i = g.agents - 1; i >= 0; i--) {
        actions[i] = (uint8_t)(x % g.actions);
        x /= g.actions;
      }
      game_joint_string(&g, actions, joint);
      snprintf(what, sizeof what, "missing key 'payoff.%s'", joint);
      return fail(err, errlen, path, 0, "", "", what);
    }
  if (!name_line)
    snprintf(g.name, sizeof g.name, "game");
  *out = g;
  return 0;
}
