#ifndef TEST_RADIO_CONTROL_H
#define TEST_RADIO_CONTROL_H

/* The radio's SplitControl and AMSend as TEP 115 and TEP 116 describe them,
 * step by step on one mote: what each call returned and each event carried,
 * in order, reported over serial. The same application runs on the Mica2's
 * CC1000 stack and on the simulator's radio. */

enum {
  AM_TEST_RADIO_FRAME = 12,
  AM_TEST_RADIO_RESULT = 13,
  TEST_RADIO_STEPS = 17,
};

typedef nx_struct test_radio_result {
  nx_uint8_t steps;                       /* results recorded so far */
  nx_uint8_t result[TEST_RADIO_STEPS];    /* error_t of each step */
} test_radio_result_t;

#endif
