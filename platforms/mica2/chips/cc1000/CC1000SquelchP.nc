#include "CC1000Const.h"

/* The clear threshold for CSMA, from the noise floor. Readings taken while
 * the channel was thought idle go into a ring of the last nine; the floor is
 * the third quietest of them, so that a reading or two taken while some mote
 * was in fact sending do not pull it down. The threshold follows the floor,
 * CC1K_SQUELCH_BUFFER counts below it, through a first-order filter of gain
 * 1/4. */
module CC1000SquelchP @safe() {
  provides interface Init;
  provides interface CC1000Squelch;
}
implementation {
  uint16_t table[CC1K_SQUELCH_TABLE_SIZE];
  uint16_t threshold;
  uint8_t next, count;

  command error_t Init.init() {
    uint8_t i;
    for (i = 0; i < CC1K_SQUELCH_TABLE_SIZE; i++)
      table[i] = CC1K_SQUELCH_INIT + CC1K_SQUELCH_BUFFER;
    atomic threshold = CC1K_SQUELCH_INIT;
    next = 0;
    count = 0;
    return SUCCESS;
  }

  /* The k-th largest entry (k from 1), by counting: nine entries need no
   * sort. */
  uint16_t kthQuietest(uint8_t k) {
    uint8_t i, j;
    for (i = 0; i < CC1K_SQUELCH_TABLE_SIZE; i++) {
      uint8_t above = 0, equal = 0;
      for (j = 0; j < CC1K_SQUELCH_TABLE_SIZE; j++) {
        if (table[j] > table[i])
          above++;
        else if (table[j] == table[i])
          equal++;
      }
      if (above < k && above + equal >= k)
        return table[i];
    }
    return table[0];
  }

  command void CC1000Squelch.adjust(uint16_t reading) {
    int16_t target, t;
    table[next] = reading;
    if (++next == CC1K_SQUELCH_TABLE_SIZE)
      next = 0;
    if (count <= CC1K_SQUELCH_SETTLED_COUNT)
      count++;
    target = (int16_t)kthQuietest(3) - CC1K_SQUELCH_BUFFER;
    if (target < 0)
      target = 0;   /* a floor stronger than the buffer: any reading above 0 is clear */
    atomic {
      t = (int16_t)threshold;
      t += (target - t) / 4;
      threshold = (uint16_t)t;
    }
  }

  async command uint16_t CC1000Squelch.get() {
    atomic return threshold;
  }

  command bool CC1000Squelch.settled() {
    return count > CC1K_SQUELCH_SETTLED_COUNT;
  }
}
