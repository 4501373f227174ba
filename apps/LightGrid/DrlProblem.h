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

#endif
