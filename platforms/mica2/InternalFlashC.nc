/* The ATmega128's 4 KB EEPROM. */
configuration InternalFlashC {
  provides interface InternalFlash;
}
implementation {
  components InternalFlashP;
  InternalFlash = InternalFlashP;
}
