#include "CC1000Const.h"
#include "RadioActivity.h"

/* The CC1000's configuration: the init and calibration sequence, tuning to
 * a preset or to any frequency, the power states and the output power. The
 * datasheet's order is followed throughout: reset with the crystal running,
 * program the modem, tune, then calibrate the receive and the transmit
 * synthesizer paths each with the amplifier off. Every write to MAIN, the
 * register that sets the power state, is followed by RadioActivity.changed
 * (for the Mica2's ActivityTimeC; nothing when it is not wired). */
module CC1000ControlP @safe() {
  provides interface CC1000Control;
  provides interface RadioActivity;
  uses interface HplCC1000;
  uses interface BusyWait<TMicro, uint16_t>;
}
implementation {
  uint8_t txCurrent, rxCurrent, power;
  bool calibrationFailed;

  /* MAIN is only ever written with one of the CC1K_MAIN_* states; of those
   * only RX and TX have the receiver or the transmitter on. */
  void setMain(uint8_t main) {
    call HplCC1000.write(CC1K_MAIN, main);
    signal RadioActivity.changed(main == CC1K_MAIN_RX ? RADIO_ACTIVITY_RX
                                 : main == CC1K_MAIN_TX ? RADIO_ACTIVITY_TX : RADIO_ACTIVITY_OFF);
  }

  void writeRegs(uint8_t first, const uint8_t* values, uint8_t n) {
    uint8_t i;
    for (i = 0; i < n; i++)
      call HplCC1000.write(first + i, values[i]);
  }

  /* One calibration of the synthesizer path MAIN has selected: start it and
   * poll for CAL_COMPLETE, bounded, so that a board without a working chip
   * still boots. */
  void calibrateOne() {
    uint16_t polls;
    call HplCC1000.write(CC1K_CAL, _BV(CC1K_CAL_START) | CC1K_CAL_SETTING);
    for (polls = 0; polls < CC1K_CAL_MAX_POLLS; polls++)
      if (call HplCC1000.read(CC1K_CAL) & _BV(CC1K_CAL_COMPLETE))
        break;
    if (polls == CC1K_CAL_MAX_POLLS)
      calibrationFailed = TRUE;
    call HplCC1000.write(CC1K_CAL, CC1K_CAL_SETTING);
  }

  void calibrate() {
    calibrationFailed = FALSE;
    call HplCC1000.write(CC1K_PA_POW, 0);
    call HplCC1000.write(CC1K_TEST4, CC1K_TEST4_SETTING);

    setMain(CC1K_MAIN_RX);
    call HplCC1000.write(CC1K_CURRENT, rxCurrent);
    calibrateOne();

    setMain(CC1K_MAIN_TX);
    call HplCC1000.write(CC1K_CURRENT, txCurrent);
    call HplCC1000.write(CC1K_PA_POW, 0);
    calibrateOne();

    call CC1000Control.rxMode();
  }

  command void CC1000Control.init() {
    setMain(CC1K_MAIN_RESET);
    setMain(CC1K_MAIN_CORE_ON);
    call BusyWait.wait(CC1K_CORE_SETTLE_US);

    call HplCC1000.write(CC1K_MODEM2, 0);
    call HplCC1000.write(CC1K_MODEM1, CC1K_MODEM1_SETTING);
    call HplCC1000.write(CC1K_MODEM0, CC1K_MODEM0_SETTING);
    call HplCC1000.write(CC1K_FSCTRL, CC1K_FSCTRL_SETTING);

#ifdef CC1K_MANUAL_FREQ
    call CC1000Control.tuneManual(CC1K_MANUAL_FREQ);
#else
    call CC1000Control.tunePreset(CC1K_DEFAULT_FREQ);
#endif
    power = cc1k_default_power();   /* a manual frequency keeps it too */
    call CC1000Control.off();
  }

  command void CC1000Control.tunePreset(uint8_t preset) {
    cc1k_preset_t p;
    if (preset >= CC1K_PRESETS)
      preset = CC1K_DEFAULT_FREQ;
    memcpy_P(&p, &CC1K_PRESET_TABLE[preset], sizeof p);
    atomic {
      writeRegs(CC1K_FREQ_2A, p.regs, CC1K_PRESET_REGS);
      call HplCC1000.write(CC1K_MATCH, p.match);
      rxCurrent = p.rxCurrent;
      txCurrent = p.txCurrent;
      power = p.regs[CC1K_PA_POW - CC1K_FREQ_2A];
      calibrate();
    }
  }

  /* The synthesizer word for f: f * REFDIV / 900, since the step is
   * 14745600 / REFDIV / 16384 Hz. Computed in two parts to stay in 32 bits. */
  uint32_t word(uint32_t f, uint8_t refdiv) {
    return (f / 900) * refdiv + ((f % 900) * refdiv + 450) / 900;
  }

  /* The receiver's LO sits 150 kHz above the channel, on a half-integer
   * multiple of the reference (FREQ_A + 8192 a multiple of 8192), which
   * keeps the synthesizer's fractional spurs out of the channel. Of the
   * references the PLL allows (REFDIV 6..14) the one that lands the LO
   * nearest the wanted one is taken. The transmitter's tones sit half the
   * FSK separation either side of the channel the receiver got. */
  command uint32_t CC1000Control.tuneManual(uint32_t hz) {
    uint32_t lo = hz + CC1K_IF_HZ, bestError = 0xFFFFFFFFUL, bestLo = 0, bestHalfSteps = 0;
    uint32_t freqA, freqB;
    uint16_t fsep;
    uint8_t refdiv, bestRefdiv = 0, regs[CC1K_PRESET_REGS];
    bool low = hz < 400000000UL, high = hz > 500000000UL;

    if (hz < 300000000UL || hz > 1000000000UL)
      return 0;
    bestRefdiv = 0;
    for (refdiv = 6; refdiv <= 14; refdiv++) {
      /* Half steps of the reference: (2 * lo * refdiv / 14745600), rounded. */
      uint32_t halfSteps = (word(lo, refdiv) + 4096) / 8192;
      uint32_t tuned = halfSteps * (CC1K_XTAL_HZ / 2 / refdiv)
                     + halfSteps * ((CC1K_XTAL_HZ / 2) % refdiv) / refdiv;
      uint32_t error = tuned > lo ? tuned - lo : lo - tuned;
      /* The synthesizer takes words of CC1K_FREQ_MIN..CC1K_FREQ_MAX only,
       * which rules out the coarse references at the low bands. */
      uint32_t lowTone = word(tuned - CC1K_IF_HZ - CC1K_FSK_SEPARATION_HZ / 2, refdiv) - 8192;
      if ((halfSteps - 1) * 8192 < CC1K_FREQ_MIN || (halfSteps - 1) * 8192 > CC1K_FREQ_MAX
          || lowTone < CC1K_FREQ_MIN || lowTone > CC1K_FREQ_MAX)
        continue;
      if (error < bestError) {
        bestError = error;
        bestRefdiv = refdiv;
        bestLo = tuned;
        bestHalfSteps = halfSteps;
      }
    }
    if (bestRefdiv == 0)
      return 0;
    freqA = (bestHalfSteps - 1) * 8192;
    freqB = word(bestLo - CC1K_IF_HZ - CC1K_FSK_SEPARATION_HZ / 2, bestRefdiv) - 8192;
    fsep = (uint16_t)word(CC1K_FSK_SEPARATION_HZ, bestRefdiv);

    regs[0] = (uint8_t)(freqA >> 16); regs[1] = (uint8_t)(freqA >> 8); regs[2] = (uint8_t)freqA;
    regs[3] = (uint8_t)(freqB >> 16); regs[4] = (uint8_t)(freqB >> 8); regs[5] = (uint8_t)freqB;
    regs[6] = (uint8_t)(fsep >> 8); regs[7] = (uint8_t)fsep;
    /* The datasheet's currents, front end and match for each band. */
    rxCurrent = low ? 0x84 : high ? 0x8c : 0x44;
    txCurrent = low ? 0x91 : high ? 0xf3 : 0x81;
    regs[8] = rxCurrent;
    regs[9] = high ? 0x32 : 0x02;
    power = high ? 0x80 : 0x0f;
    regs[10] = power;
    regs[11] = (uint8_t)(bestRefdiv << 3);
    atomic {
      writeRegs(CC1K_FREQ_2A, regs, CC1K_PRESET_REGS);
      call HplCC1000.write(CC1K_MATCH, high ? 0x10 : 0x70);
      calibrate();
    }
    return bestLo - CC1K_IF_HZ;
  }

  async command void CC1000Control.coreOn() {
    setMain(CC1K_MAIN_CORE_ON);
  }

  async command void CC1000Control.biasOn() {
    setMain(CC1K_MAIN_BIAS_ON);
  }

  async command void CC1000Control.rxMode() {
    uint8_t current;
    atomic current = rxCurrent;
    call HplCC1000.write(CC1K_CURRENT, current);
    call HplCC1000.write(CC1K_PA_POW, 0);
    setMain(CC1K_MAIN_RX);
    call BusyWait.wait(CC1K_RX_SETTLE_US);
  }

  /* The amplifier comes on only once the synthesizer has settled on the
   * transmit frequency, so nothing is radiated off channel. */
  async command void CC1000Control.txMode() {
    uint8_t current, pa;
    atomic {
      current = txCurrent;
      pa = power;
    }
    setMain(CC1K_MAIN_TX);
    call HplCC1000.write(CC1K_CURRENT, current);
    call BusyWait.wait(CC1K_TX_SETTLE_US);
    call HplCC1000.write(CC1K_PA_POW, pa);
    call BusyWait.wait(CC1K_PA_SETTLE_US);
  }

  async command void CC1000Control.off() {
    setMain(CC1K_MAIN_POWER_DOWN);
    call HplCC1000.write(CC1K_PA_POW, 0);
  }

  async command void CC1000Control.setRFPower(uint8_t p) {
    atomic power = p;
  }

  async command uint8_t CC1000Control.getRFPower() {
    atomic return power;
  }

  async command bool CC1000Control.calibrated() {
    atomic return !calibrationFailed;
  }

  default async event void RadioActivity.changed(uint8_t state) { }
}
