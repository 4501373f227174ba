#include "sim_eeprom.h"

module SimInternalFlashP @safe() {
  provides interface InternalFlash;
}
implementation {
  command error_t InternalFlash.write(void* addr, void* buf, uint16_t size) {
    return sim_eeprom_write((uint16_t)(uintptr_t)addr, buf, size) == 0 ? SUCCESS : EINVAL;
  }

  command error_t InternalFlash.read(void* addr, void* buf, uint16_t size) {
    return sim_eeprom_read((uint16_t)(uintptr_t)addr, buf, size) == 0 ? SUCCESS : EINVAL;
  }
}
