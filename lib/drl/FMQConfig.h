#ifndef FMQ_CONFIG_H
#define FMQ_CONFIG_H

/* What the two FMQ learners (fmq, fmqb) share. Constants as recalled from the
 * paper (algorithms reference 6.1, not re-verified): c = 10 and the
 * temperature T(x) = e^(-s x) max_temp + 1 with s = 0.006 and max_temp = 499,
 * for a two-agent, three-action game with payoffs within +-30. The schedule is
 * scaled to the problem, which is what the paper's numbers mean for it:
 *   s = 0.054 / (joint actions): 0.006 for 3 x 3 games, 0.00022 for the 243
 *     joint actions of five motes (the temperature reaches 1 by about
 *     iteration 60,000 instead of 1,500);
 *   max_temp = 16 x the largest reward magnitude: 480 for the climbing game,
 *     37,440 for Setting 2's global reward.
 * Measured on Setting 2 (6 seeds): with the paper's constants unscaled no run
 * converged; scaled, 5 of 6. Each is a -D away. */
#ifndef DRL_FMQ_C
#define DRL_FMQ_C 10
#endif
#ifndef DRL_FMQ_MAX_TEMP
#define DRL_FMQ_MAX_TEMP (16UL * DRL_REWARD_BOUND)
#endif
/* round(2^32 e^-s) to second order in s (the third-order term is below
 * 2^32 x 4e-8, under 200 of 2^32). */
#define FMQ_JOINT_ACTIONS ((uint32_t)DRL_POW(DRL_ACTIONS, DRL_AGENTS))
#ifndef DRL_FMQ_DECAY32
#define DRL_FMQ_DECAY32 (4294967295UL - 231928234UL / FMQ_JOINT_ACTIONS + \
                         6262062UL / (FMQ_JOINT_ACTIONS * FMQ_JOINT_ACTIONS) + 1UL)
#endif
/* fmqb: a target within this many 1/256 reward units of maxR counts as maxR
 * again (default a quarter unit: payoffs one unit apart, as 6 and 7 in the
 * climbing game, stay apart). */
#ifndef DRL_FMQ_TOLERANCE256
#define DRL_FMQ_TOLERANCE256 64
#endif

/* FMQ assumes a common reward: by default the global reward, rebuilt by
 * messaging as GR does (one broadcast per mote per iteration; a reward missing
 * after DRL_EXCHANGE_TIMEOUT_MS is the last one heard from that mote). With
 * -DDRL_REWARD=DRL_REWARD_LOCAL it uses the mote's own reward and sends
 * nothing. */
#ifndef DRL_REWARD
#define DRL_REWARD DRL_REWARD_GLOBAL
#endif
#include "RewardChoice.h"
/* EV = Q + c freq maxR must fit as well as Q. */
#define FMQ_Q_FRAC DRL_FRAC_FOR((1 + DRL_FMQ_C) * DRL_VALUE_BOUND(DRL_REWARD_BOUND))

#endif
