#include "Timer.h"

module BlinkC @safe() {
  uses interface Boot;
  uses interface Leds;
  uses interface Timer<TMilli> as Timer0;
  uses interface Timer<TMilli> as Timer1;
  uses interface Timer<TMilli> as Timer2;
}
implementation {
  /* Periods in binary milliseconds (1/1024 s). */
  enum {
    LED0_PERIOD = 250,
    LED1_PERIOD = 500,
    LED2_PERIOD = 1000,
  };

  event void Boot.booted() {
    call Timer0.startPeriodic(LED0_PERIOD);
    call Timer1.startPeriodic(LED1_PERIOD);
    call Timer2.startPeriodic(LED2_PERIOD);
  }

  event void Timer0.fired() { call Leds.led0Toggle(); }
  event void Timer1.fired() { call Leds.led1Toggle(); }
  event void Timer2.fired() { call Leds.led2Toggle(); }
}
