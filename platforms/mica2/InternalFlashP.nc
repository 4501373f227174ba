#include <avr/eeprom.h>

/* Through avr-libc's EEPROM routines: a read is a few cycles a byte; a
 * write waits about 8.5 ms for each byte that changes (the EEPROM's own
 * programming time, with the CPU active), so callers write rarely. */
module InternalFlashP @safe() {
  provides interface InternalFlash;
}
implementation {
  enum { EEPROM_BYTES = 4096 };

  bool inRange(void* addr, uint16_t size) {
    uint16_t a = (uint16_t)addr;
    return a <= EEPROM_BYTES && size <= EEPROM_BYTES - a;
  }

  command error_t InternalFlash.write(void* addr, void* buf, uint16_t size) {
    if (!inRange(addr, size))
      return EINVAL;
    eeprom_update_block(buf, addr, size);
    return SUCCESS;
  }

  command error_t InternalFlash.read(void* addr, void* buf, uint16_t size) {
    if (!inRange(addr, size))
      return EINVAL;
    eeprom_read_block(buf, addr, size);
    return SUCCESS;
  }
}
