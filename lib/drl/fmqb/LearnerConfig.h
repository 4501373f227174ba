#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* FMQ extended to states, second way (FMQP.nc): maxR(s,a) and its frequency
 * are kept on the bootstrapped target r + gamma max_b Q(s',b). */
#define DRL_NAME "fmqb"
#include "FMQConfig.h"

#endif
