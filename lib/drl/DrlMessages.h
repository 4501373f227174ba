#ifndef DRL_MESSAGES_H
#define DRL_MESSAGES_H

/* The learners' radio messages. Each carries the low 16 bits of the room's
 * iteration number, so that a receiver recognises a message that comes late
 * (for an iteration it has closed) or twice.
 *
 * The kinds that carry one number per mote and iteration (a local reward, a
 * state value, a TD error) share the layout of drl_scalar_msg and differ by
 * AM type. */

enum {
  AM_DRL_REWARD = 0x60,    /* a mote's local reward (GR, DR, OptDRL, FMQ) */
  AM_DRL_VALUE = 0x61,     /* a mote's value max_b Q(s', b) (DVF) */
  AM_DRL_DELTA = 0x62,     /* a mote's part of the global TD error (CQL) */
  AM_DRL_VE_UP = 0x63,     /* variable elimination: a conditional payoff table (CQL) */
  AM_DRL_VE_DOWN = 0x64,   /* variable elimination: a fixed action (CQL) */
  AM_DRL_REPORT = 0x65,    /* state and reward to the centralized learner */
  AM_DRL_JOINT = 0x66,     /* the centralized learner's joint action */
};

/* Variable elimination's forward pass: the sender's conditional payoff table
 * over `scope` (a bitmask of agents), only its first 3^|scope| entries sent. */
#ifndef DRL_VE_MSG_ENTRIES
#define DRL_VE_MSG_ENTRIES 27
#endif
typedef nx_struct drl_ve_up_msg {
  nx_uint16_t iteration;
  nx_uint8_t scope;
  nx_int16_t table[DRL_VE_MSG_ENTRIES];
} drl_ve_up_msg_t;

/* Variable elimination's backward pass: the sender's action in the greedy
 * joint action, and the action it chose (explored) in this iteration. */
typedef nx_struct drl_ve_down_msg {
  nx_uint16_t iteration;
  nx_uint8_t best;
  nx_uint8_t chosen;
} drl_ve_down_msg_t;

/* To the centralized learner: a mote's new state and local reward. */
typedef nx_struct drl_report_msg {
  nx_uint16_t iteration;
  nx_uint8_t state;
  nx_int32_t reward;
} drl_report_msg_t;

/* From the centralized learner: the joint action to play in `iteration` and
 * the greedy joint action, as joint indices (agent i's action is digit i in
 * base DRL_ACTIONS, agent 0 least significant). */
typedef nx_struct drl_joint_msg {
  nx_uint16_t iteration;
  nx_uint16_t chosen;
  nx_uint16_t greedy;
} drl_joint_msg_t;

typedef nx_struct drl_scalar_msg {
  nx_uint16_t iteration;
  nx_int32_t value;
} drl_scalar_msg_t;

#endif
