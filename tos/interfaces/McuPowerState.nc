interface McuPowerState {
  async command void update();
}
