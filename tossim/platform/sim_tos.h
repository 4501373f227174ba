#ifndef SIM_TOS_H
#define SIM_TOS_H

#include "sim_core.h"

#define TOS_NODE_ID ((uint16_t)sim_node())
#define dbg(s, ...) sim_dbg(s, __VA_ARGS__)
#define dbgerror(s, ...) sim_dbg(s, __VA_ARGS__)
#define dbg_clear(s, ...) sim_dbg(s, __VA_ARGS__)
#define dbgerror_clear(s, ...) sim_dbg(s, __VA_ARGS__)

#endif
