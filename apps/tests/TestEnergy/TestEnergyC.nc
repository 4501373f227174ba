module TestEnergyC @safe() {
  uses {
    interface Boot;
    interface Leds;
    interface SplitControl as RadioControl;
    interface Timer<TMilli> as RadioTimer;
    interface Timer<TMilli> as LedTimer;
  }
}
implementation {
  enum { RADIO_ON_MS = 10240, LED_ON_MS = 2048 };

  event void Boot.booted() {
    call RadioControl.start();
    call Leds.led0On();
    call LedTimer.startOneShot(LED_ON_MS);
  }

  event void RadioControl.startDone(error_t err) {
    call RadioTimer.startOneShot(RADIO_ON_MS);
  }

  event void RadioTimer.fired() { call RadioControl.stop(); }
  event void RadioControl.stopDone(error_t err) { }
  event void LedTimer.fired() { call Leds.led0Off(); }
}
