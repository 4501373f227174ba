/* The CC1000's power states, tuning and output power. */
interface CC1000Control {
  /* Resets the chip, programs the modem, tunes it to the build's frequency,
   * calibrates both synthesizer paths and powers it down. */
  command void init();
  /* Crystal on; then crystal and bias on; then receive or transmit mode. The
   * callers wait the settling times. */
  async command void coreOn();
  async command void biasOn();
  async command void rxMode();
  async command void txMode();
  /* Everything down. */
  async command void off();
  /* Tunes to one of the CC1K_*_MHZ presets (CC1000Const.h). */
  command void tunePreset(uint8_t preset);
  /* Tunes as close to hz as the synthesizer goes; returns the channel's
   * frequency in Hz, or 0 if hz is outside the chip's range. */
  command uint32_t tuneManual(uint32_t hz);
  /* PA_POW while transmitting. */
  async command void setRFPower(uint8_t power);
  async command uint8_t getRFPower();
  /* FALSE when a calibration did not complete. */
  async command bool calibrated();
}
