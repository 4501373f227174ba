#ifndef DRL_PROBLEM_H
#define DRL_PROBLEM_H

/* The problem lib/drl's learners are built for: the light grid, with the
 * constants that lightgrid-gen derives from the setting file. */
#include "LightGridSetting.h"

#define DRL_STATES 3            /* light class at the mote's cell */
#define DRL_ACTIONS 3           /* lamp level */
#define DRL_AGENTS LG_SETTING_MOTES
#define DRL_LOCAL_REWARD_MIN LG_SETTING_LOCAL_REWARD_MIN
#define DRL_LOCAL_REWARD_MAX LG_SETTING_LOCAL_REWARD_MAX
#define DRL_GLOBAL_REWARD_MIN LG_SETTING_GLOBAL_REWARD_MIN
#define DRL_GLOBAL_REWARD_MAX LG_SETTING_GLOBAL_REWARD_MAX
/* Coordination graph: bit j of entry i is set when agents i and j are neighbours. */
#define DRL_NEIGHBOURS LG_SETTING_NEIGHBOURS
#define DRL_NEIGHBOUR_COUNT LG_SETTING_NEIGHBOUR_COUNT

/* Mote k of the setting is node k; node 0 is the room's. Agents are indexed
 * from 0. */
#define DRL_AGENT_OF_NODE(node) ((uint8_t)((node) - 1))
#define DRL_NODE_OF_AGENT(agent) ((am_addr_t)((agent) + 1))
#define DRL_NODE_IS_AGENT(node) ((node) >= 1 && (node) <= DRL_AGENTS)
#define DRL_ALL_AGENTS ((uint8_t)((1U << DRL_AGENTS) - 1))

#endif
