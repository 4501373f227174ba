/* The LEDs sit on active-low pins: clearing a pin lights its LED. */
module LedsP @safe() {
  provides interface Init;
  provides interface Leds;
  uses interface GeneralIO as Led0;
  uses interface GeneralIO as Led1;
  uses interface GeneralIO as Led2;
}
implementation {
  /* Each pin is driven high (dark) before it becomes an output, so no LED
   * flashes for the few cycles in between. */
  command error_t Init.init() {
    atomic {
      call Led0.set();
      call Led1.set();
      call Led2.set();
      call Led0.makeOutput();
      call Led1.makeOutput();
      call Led2.makeOutput();
    }
    return SUCCESS;
  }

  async command void Leds.led0On() { call Led0.clr(); }
  async command void Leds.led0Off() { call Led0.set(); }
  async command void Leds.led0Toggle() { call Led0.toggle(); }
  async command void Leds.led1On() { call Led1.clr(); }
  async command void Leds.led1Off() { call Led1.set(); }
  async command void Leds.led1Toggle() { call Led1.toggle(); }
  async command void Leds.led2On() { call Led2.clr(); }
  async command void Leds.led2Off() { call Led2.set(); }
  async command void Leds.led2Toggle() { call Led2.toggle(); }

  async command uint8_t Leds.get() {
    uint8_t val = 0;
    atomic {
      if (!call Led0.get()) val |= LEDS_LED0;
      if (!call Led1.get()) val |= LEDS_LED1;
      if (!call Led2.get()) val |= LEDS_LED2;
    }
    return val;
  }

  async command void Leds.set(uint8_t val) {
    atomic {
      if (val & LEDS_LED0) call Led0.clr(); else call Led0.set();
      if (val & LEDS_LED1) call Led1.clr(); else call Led1.set();
      if (val & LEDS_LED2) call Led2.clr(); else call Led2.set();
    }
  }
}
