#ifndef LIGHTGRID_PERIOD_H
#define LIGHTGRID_PERIOD_H

/* The iteration period, which the room paces (LightGridP tells the
 * simulator's room; the room node is built with it): what the learner's
 * messages need (its DRL_PERIOD_MS, 250 ms if it sets none), plus, when the
 * room is a room node over the radio (LIGHTGRID_RADIO_ROOM), the room's own
 * beacon, acts and outcome (ROOM_RADIO_MS). */

#include "Drl.h"
#include "room_timing.h"

#ifndef LIGHTGRID_PERIOD_MS
#ifdef DRL_PERIOD_MS
#define LIGHTGRID_LEARNER_MS DRL_PERIOD_MS
#else
#define LIGHTGRID_LEARNER_MS 250
#endif
#ifdef LIGHTGRID_RADIO_ROOM
#define LIGHTGRID_PERIOD_MS (LIGHTGRID_LEARNER_MS + ROOM_RADIO_MS)
#else
#define LIGHTGRID_PERIOD_MS LIGHTGRID_LEARNER_MS
#endif
#endif

#if LIGHTGRID_PERIOD_MS <= ROOM_ACT_WINDOW_MS
#error "LIGHTGRID_PERIOD_MS must be longer than the room's act window (ROOM_ACT_WINDOW_MS)"
#endif

#endif
