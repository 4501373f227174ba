#ifndef TOS_H
#define TOS_H

/* Included before every nesC file (-fnesc-include=tos): the types every
 * TinyOS 2 component may use without naming a header. */

#include <stddef.h>
#include <string.h>
#include <stdint.h>

typedef uint8_t bool;
enum { FALSE = 0, TRUE = 1 };

typedef nx_int8_t nx_bool;

#ifndef NULL
#define NULL ((void *)0)
#endif

#define TOS_BCAST_ADDR 0xFFFF

#include "TinyError.h"

#ifdef TOSSIM
/* In the simulator one process holds every mote: a mote's id is the id of the
 * mote whose event is running, and dbg() goes to the simulator's channels. */
#include "sim_tos.h"
#else
uint16_t TOS_NODE_ID = 1;
#define dbg(s, ...)
#define dbgerror(s, ...)
#define dbg_clear(s, ...)
#define dbgerror_clear(s, ...)
#endif

#ifndef PLATFORM_BOOTSTRAP_DEFINED
#define platform_bootstrap() {}
#endif

#ifndef TOSH_DATA_LENGTH
#define TOSH_DATA_LENGTH 28
#endif

#endif
