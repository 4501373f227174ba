#ifndef SIM_ADVERSARY_H
#define SIM_ADVERSARY_H

/* A rogue node for security studies: a radio of the simulation that no
 * firmware drives (sim_radio_set_rogue), which hears every frame on the air
 * and attacks the motes' messages in one of three ways:
 *
 *   forge[:value=V,types=T+T..]  after each genuine value or reward frame
 *       (AM types 0x60 0x61 0x62 by default: lib/drl's scalar messages) it
 *       sends one in the same sender's name, for the next iteration and
 *       carrying V (default 2^30) instead: it arrives before the genuine
 *       one, which the receiver then drops as a duplicate;
 *   replay[:delay=S]  every genuine frame is sent again, unchanged, S
 *       seconds later (default 1.0);
 *   jam[:share=P]  in every 10 ms the rogue transmits 10 ms of noise (a
 *       frame no receiver takes) with probability P (default 0.1).
 *
 * Its draws come from its own generator, seeded from the simulation's
 * seed, so the rest of the run draws what it would draw without it. */

#include <stdint.h>

/* Configures the rogue on radio `radio` from a spec as above: 0, or -1
 * with sim_error() set naming what is wrong with it. */
int sim_adversary_configure(const char *spec, int radio, uint64_t seed);
/* Frames the rogue sent. */
uint64_t sim_adversary_sent(void);

#endif
