#include "Timer.h"
#include "hardware.h"

/* Busy waits in microseconds on the Mica2: a four-cycle loop, 1.8432 loops a
 * microsecond at 7.3728 MHz. Good for the radio's settling times, up to
 * 35 ms in one call. */
module BusyWaitMicroC @safe() {
  provides interface BusyWait<TMicro, uint16_t>;
}
implementation {
  async command void BusyWait.wait(uint16_t dt) {
    /* 1887 / 1024 = 1.8428 loops per microsecond. */
    uint16_t loops = (uint16_t)(((uint32_t)dt * 1887) >> 10);
    if (loops)
      _delay_loop_2(loops);
  }
}
