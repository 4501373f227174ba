#ifndef CRC_H
#define CRC_H

/* CRC-16/XMODEM: polynomial 0x1021, MSB first, initial value 0, no final xor.
 * Used by the serial stack (TEP 113) and the CC1000 radio stack. Computed bit by
 * bit: eight shifts cost less flash than a 512-byte table on a 128 KB part. */
static inline uint16_t crcByte(uint16_t crc, uint8_t b)
{
  uint8_t i;
  crc ^= (uint16_t)b << 8;
  for (i = 0; i < 8; i++)
    crc = (crc & 0x8000) ? (uint16_t)((crc << 1) ^ 0x1021) : (uint16_t)(crc << 1);
  return crc;
}

#endif
