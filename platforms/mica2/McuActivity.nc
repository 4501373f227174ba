/* The MCU's sleeps and wake-ups, for a meter of its active time (the
 * Mica2's ActivityTimeC). McuSleepC calls goingToSleep() before it works
 * out the sleep mode (so that an interrupt the meter needs only while the
 * MCU is awake is off by then and does not keep it in IDLE), sleeping() as
 * the last thing before the sleep instruction and woken() as the first
 * thing after it. An interrupt handler that often wakes the MCU calls
 * woken() first thing too, so that its own run counts as active time: the
 * MCU runs the handler that woke it before it returns to McuSleepC. All
 * three are called with interrupts off. */
interface McuActivity {
  async command void goingToSleep();
  async command void sleeping();
  async command void woken();
}
