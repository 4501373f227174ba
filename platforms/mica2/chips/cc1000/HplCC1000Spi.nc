/* The CC1000's data path: the radio clocks its data into the MCU's SPI port,
 * which runs as a slave, one byte every radio byte time. Each byte comes as
 * dataReady from the interrupt; while transmitting, the byte written with
 * writeByte during one dataReady goes on air during the next byte time. */
interface HplCC1000Spi {
  async command void writeByte(uint8_t data);
  /* Data lines as outputs (transmit) or inputs (receive). */
  async command void txMode();
  async command void rxMode();
  /* The byte interrupt on, with the port enabled; and both off. */
  async command void enableIntr();
  async command void disableIntr();
  async event void dataReady(uint8_t data);
}
