#include "Timer.h"

/* One virtual millisecond timer, multiplexed on the platform's HilTimerMilliC. */
generic configuration TimerMilliC() {
  provides interface Timer<TMilli>;
}
implementation {
  components HilTimerMilliC;
  Timer = HilTimerMilliC.TimerMilli[unique(UQ_TIMER_MILLI)];
}
