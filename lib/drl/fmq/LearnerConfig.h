#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* FMQ extended to states, first way (FMQP.nc): maxR(s,a) and its frequency
 * are kept on the immediate reward. */
#define DRL_NAME "fmq"
#include "FMQConfig.h"

#endif
