/* Blink: three timers at 250, 500 and 1000 ms each toggle one LED, so the
 * LEDs show a 3-bit counter that counts up at 4 Hz. */
configuration BlinkAppC { }
implementation {
  components MainC, BlinkC, LedsC;
  components new TimerMilliC() as Timer0;
  components new TimerMilliC() as Timer1;
  components new TimerMilliC() as Timer2;

  BlinkC.Boot -> MainC;
  BlinkC.Leds -> LedsC;
  BlinkC.Timer0 -> Timer0;
  BlinkC.Timer1 -> Timer1;
  BlinkC.Timer2 -> Timer2;
}
