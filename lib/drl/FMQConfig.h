#ifndef FMQ_CONFIG_H
#define FMQ_CONFIG_H

/* What the two FMQ learners (fmq, fmqb) share. Constants as recalled from the
 * paper (algorithms reference 6.1, not re-verified): c = 10, max_temp = 499,
 * s = 0.006 per play. The temperature is in reward units of the setting: with
 * the light grid's rewards in the thousands it is a mild temperature. */
#ifndef DRL_FMQ_C
#define DRL_FMQ_C 10
#endif
#ifndef DRL_FMQ_MAX_TEMP
#define DRL_FMQ_MAX_TEMP 499UL
#endif
/* round(2^32 e^-0.006) */
#ifndef DRL_FMQ_DECAY32
#define DRL_FMQ_DECAY32 4269274647UL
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
#if DRL_REWARD == DRL_REWARD_GLOBAL
#define DRL_MESSAGE_KINDS 1
#define DRL_KIND_REWARD 0
#define FMQ_REWARD_BOUND DRL_ABS_MAX(DRL_GLOBAL_REWARD_MIN, DRL_GLOBAL_REWARD_MAX)
#else
#define DRL_MESSAGE_KINDS 0
#define FMQ_REWARD_BOUND DRL_ABS_MAX(DRL_LOCAL_REWARD_MIN, DRL_LOCAL_REWARD_MAX)
#endif
/* EV = Q + c freq maxR must fit as well as Q. */
#define FMQ_Q_FRAC DRL_FRAC_FOR((1 + DRL_FMQ_C) * DRL_VALUE_BOUND(FMQ_REWARD_BOUND))

#endif
