#ifndef LEARNER_CONFIG_H
#define LEARNER_CONFIG_H

/* WoLF-PHC (Bowling and Veloso 2002; section 8 of the algorithms reference),
 * per state s of the mote:
 *   Q(s,a) += alpha (r + gamma max_b Q(s',b) - Q(s,a))     (as QLearnerP)
 *   C(s) += 1;  avg(s,.) += (pi(s,.) - avg(s,.)) / C(s)
 *   delta = delta_w if sum_a pi(s,a) Q(s,a) > sum_a avg(s,a) Q(s,a) (winning)
 *           else delta_l
 *   every non-greedy a gives up min(pi(s,a), delta / (|A| - 1)) to the
 *   greedy action argmax_a Q(s,a).
 * Acting: with probability epsilon (the schedule of Drl.h) a uniform action,
 * otherwise a draw from pi(s,.); the greedy action reported is argmax_a
 * pi(s,a). Deviations, for the 8-bit mote: pi and avg are Q0.16 with the
 * probabilities of a state summing to 65535 exactly (the greedy action takes
 * the remainder), and the steps are constant (delta_w = 2^-10, delta_l =
 * 4 delta_w) instead of the paper's 1/(20000 + t), which falls below one LSB
 * of Q0.16 within the run. WoLF is a learner for general-sum games: it uses
 * the mote's own reward (-DDRL_REWARD=DRL_REWARD_GLOBAL for the global one).
 * Messages: none with the local reward. */
#define DRL_NAME "wolf"
/* For the tools (tools/drl/learners.py): the learner's place and title in
 * tables and plots, its learnt tables as component.variable (int16 fixed-point
 * values, then the others: counters, policies), whether it runs on a Mica2, and
 * its messages per iteration by kind (lib/drl/README.md). */
#define DRL_ORDER 9
#define DRL_TITLE "WoLF-PHC"
#define DRL_VALUE_TABLES "WoLFP.q"
#define DRL_OTHER_TABLES "WoLFP.pi WoLFP.avg WoLFP.visits WoLFP.visitsOfState"
#define DRL_MESSAGES ""
#define DRL_MICA2 1
#define DRL_STUDIES "gamma:DRL_GAMMA16 alpha:DRL_ALPHA_SHIFT epsilon:DRL_EPSILON_FLOOR16"

#ifndef DRL_WOLF_DELTA_WIN16
#define DRL_WOLF_DELTA_WIN16 64U
#endif
#ifndef DRL_WOLF_DELTA_LOSE16
#define DRL_WOLF_DELTA_LOSE16 256U
#endif

#ifndef DRL_REWARD
#define DRL_REWARD DRL_REWARD_LOCAL
#endif
#include "RewardChoice.h"
#define WOLF_Q_FRAC DRL_FRAC_FOR(DRL_VALUE_BOUND(DRL_REWARD_BOUND))

#endif
