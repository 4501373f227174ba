#ifndef GAME_H
#define GAME_H

/* Single-state cooperative matrix games (the climbing game, the penalty game,
 * their stochastic variants), played by 2 to 4 agents through the same
 * learners and the same Room interface as the light grid. Every agent gets the
 * same reward: the payoff of the joint action played. A payoff is one value,
 * or two values drawn with probability 1/2 each (the stochastic games of
 * section 9.2 of the algorithms reference).
 *
 * File format, `key = value` lines, `#` comments:
 *   name = climbing
 *   agents = 2
 *   actions = 3
 *   payoff.<joint> = <value> [<value>]      one line per joint action
 * where <joint> is the agents' actions in agent order, agent 1 first ("01":
 * agent 1 plays 0, agent 2 plays 1). Every joint action must be given once. */

#include <stddef.h>
#include <stdint.h>

#define GAME_MAX_AGENTS 4
#define GAME_MAX_ACTIONS 3
#define GAME_MAX_JOINT 81     /* 3^4 */

typedef struct {
  char name[64];
  uint8_t agents, actions;
  int32_t payoff[GAME_MAX_JOINT][2];
} game_t;

/* 0, or -1 with one line in err naming the file, the line, the key and the value. */
int game_load(const char *path, game_t *g, char *err, size_t errlen);
uint32_t game_joint_count(const game_t *g);
uint32_t game_joint_index(const game_t *g, const uint8_t *actions);
void game_joint_string(const game_t *g, const uint8_t *actions, char *buf);
/* Twice the mean payoff, exact. */
int32_t game_mean2(const game_t *g, uint32_t joint);
/* A payoff drawn for `joint` with the caller's splitmix64 state. */
int32_t game_play(const game_t *g, uint32_t joint, uint64_t *rng);
void game_bounds(const game_t *g, int32_t *min, int32_t *max);

#endif
