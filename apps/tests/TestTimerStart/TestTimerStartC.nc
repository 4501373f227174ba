module TestTimerStartC @safe() {
  uses {
    interface Boot;
    interface Timer<TMilli> as First;
    interface Timer<TMilli> as Second;
    interface Leds;
    interface BusyWait<TMicro, uint16_t>;
  }
}
implementation {
  event void Boot.booted() { call First.startOneShot(20); }

  event void First.fired() {
    call Leds.led0On();
    call BusyWait.wait(3000);       /* the handler outlasts the tick it fired in */
    call Second.startOneShot(100);
  }

  event void Second.fired() { call Leds.led1On(); }
}
