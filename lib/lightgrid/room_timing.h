#ifndef ROOM_TIMING_H
#define ROOM_TIMING_H

/* The room's clock, shared by the room node (apps/RoomNode), its mote-side
 * client (RadioRoomC) and the simulator's built-in room (sim_room.c), so that
 * both rooms pace an experiment alike. All in milliseconds.
 *
 * An iteration starts with the room's beacon, every iteration period (the
 * application's LIGHTGRID_PERIOD_MS). The room evaluates it when every mote
 * has acted, or ROOM_ACT_WINDOW_MS after the beacon with the motes it has; a
 * beacon that nobody answers starts nothing, and the same iteration number is
 * beaconed again a period later. */

/* From the room's boot to its first beacon: time for the motes to boot. */
#ifndef ROOM_START_MS
#define ROOM_START_MS 1000
#endif
#ifndef ROOM_ACT_WINDOW_MS
#define ROOM_ACT_WINDOW_MS 230
#endif
/* The room node beacons again, for the motes it has not heard, this long
 * after the beacon, when the motes' act slots are over (RoomProtocol.h): at
 * 140 ms the fifth mote's act, sent 100 ms after it heard the beacon, was
 * often still on the air, and drew a repeat beacon and a duplicate act in
 * three iterations of four. */
#ifndef ROOM_BEACON_RETRY_MS
#define ROOM_BEACON_RETRY_MS 170
#endif
/* The built-in room's answer comes this long after the evaluation: the time
 * a light sensor needs (the room node's is its radio message). */
#ifndef ROOM_SENSE_MS
#define ROOM_SENSE_MS 10
#endif
/* What the radio exchange with a room node adds to an iteration: beacon,
 * five acts with their acknowledgements, and the outcome, on a 19.2 kbit/s
 * CC1000 with CSMA backoffs. Authenticated (tos/lib/auth), every frame is 8
 * bytes longer and tagged and checked (0.9 ms at each end), the act slots
 * are longer, and the learners' exchanges after the outcome take longer
 * too: on the chip network the longest iteration of the learners with one
 * message per iteration went from 340-400 ms to 550-600 ms. */
#ifndef ROOM_RADIO_MS
#ifdef AM_AUTH
#define ROOM_RADIO_MS 400
#else
#define ROOM_RADIO_MS 250
#endif
#endif

#endif
