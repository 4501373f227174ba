/* The MCU's own non-volatile memory (on the ATmega128, its 4 KB EEPROM),
 * as TinyOS 2.1.2 names it: addresses count from 0; both calls return when
 * the bytes are read or written. A write changes only the bytes that
 * differ, which is what the EEPROM's 100,000 writes per cell are spent on. */
interface InternalFlash {
  command error_t write(void* addr, void* buf, uint16_t size);
  command error_t read(void* addr, void* buf, uint16_t size);
}
