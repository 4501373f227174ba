#ifndef TEST_LEARNER_REPLAY_H
#define TEST_LEARNER_REPLAY_H

#ifndef REPLAY_ITERATIONS
#define REPLAY_ITERATIONS 500
#endif
#ifndef REPLAY_SEED
#define REPLAY_SEED 12345U
#endif

enum { AM_REPLAY_DONE = 0x5d };

/* Sent once the sequence is over. */
typedef nx_struct replay_done {
  nx_uint32_t iterations;
  nx_uint32_t actions_hash;   /* FNV-1a of every chosen action, in order */
  nx_uint32_t failed;         /* learn() calls that did not update */
} replay_done_t;

#endif
