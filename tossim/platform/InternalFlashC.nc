/* The mote's EEPROM in the simulator (tossim/core/sim_eeprom.h). */
configuration InternalFlashC {
  provides interface InternalFlash;
}
implementation {
  components SimInternalFlashP;
  InternalFlash = SimInternalFlashP;
}
