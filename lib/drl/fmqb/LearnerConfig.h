#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* FMQ extended to states, second way (FMQP.nc): maxR(s,a) and its frequency
 * are kept on the bootstrapped target r + gamma max_b Q(s',b). */
#define DRL_NAME "fmqb"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 7
#define DRL_TITLE "FMQ-b"
#define DRL_VALUE_TABLES "FMQP.q FMQP.maxR"
#define DRL_OTHER_TABLES "FMQP.n FMQP.nmax FMQP.visits"
#define DRL_MESSAGES "reward:motes"
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_ALPHA_SHIFT"
#include "FMQConfig.h"

#endif
