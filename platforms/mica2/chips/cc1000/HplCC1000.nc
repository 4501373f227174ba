/* The CC1000's three-wire configuration bus (PALE, PCLK, PDATA) and its
 * CHP_OUT status line. */
interface HplCC1000 {
  /* Writes one configuration register. */
  async command void write(uint8_t addr, uint8_t data);
  /* Reads one configuration register. */
  async command uint8_t read(uint8_t addr);
  /* CHP_OUT: the PLL's lock indication. */
  async command bool getLOCK();
}
