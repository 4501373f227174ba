#include "CC1000Const.h"
#include "Timer.h"

/* Medium access for the CC1000: radio power (SplitControl), CSMA, and the
 * noise floor that clear-channel assessment compares against.
 *
 * A frame to send first waits an initial backoff of 1-32 radio bytes,
 * counted down on the bytes the engine hears while listening. Then the
 * channel is sampled on the RSSI (up to CC1K_MAX_RSSI_SAMPLES readings):
 * one reading above the clear threshold sends the frame; a preamble heard
 * during the backoff, or no clear reading, starts a congestion backoff of
 * 1-16 bytes; a frame received meanwhile pauses the count. After
 * CC1K_MAX_CONGESTIONS congestion backoffs in a row the frame fails (EBUSY). With CCA off the
 * frame goes on the next byte, without backoff or sampling.
 *
 * While the radio is on and idle, the noise floor is sampled every
 * CC1K_SQUELCH_INTERVAL_FAST_MS until the estimate has settled, then every
 * CC1K_SQUELCH_INTERVAL_SLOW_MS. There is no low-power listening: the
 * receiver stays on from start() to stop(). */
module CC1000CsmaP @safe() {
  provides {
    interface Init;
    interface SplitControl;
    interface CsmaControl;
  }
  uses {
    interface ByteRadio;
    interface CC1000Control;
    interface CC1000Squelch;
    interface Random;
    interface Timer<TMilli> as SquelchTimer;
    interface BusyWait<TMicro, uint16_t>;
    interface ReadNow<uint16_t> as RssiChannel;
    interface ReadNow<uint16_t> as RssiNoise;
    async command void cancelRssi();
    async command void rssiOff();
  }
}
implementation {
  enum {
    S_OFF,    /* zero: the idle state in every build */
    S_IDLE,   /* listening, outside any frame */
    S_RX,     /* a frame is coming in */
    S_TX,     /* a frame is going out */
  };

  uint8_t state;
  uint8_t control;     /* a startDone or stopDone still to be signalled */
  uint8_t congestions; /* congestion backoffs of the frame waiting */
  bool txPending;
  bool sampling;       /* a clear-channel reading is under way */
  bool ccaOff;
  uint8_t backoff;     /* bytes still to wait */
  uint8_t samples;
  uint16_t noiseReading;

  enum { C_NONE, C_STARTING, C_STOPPING };

  /* TEP 115: between start() and its startDone (stop() and its stopDone)
   * both calls return EBUSY. A radio whose synthesizer did not calibrate at
   * boot cannot be tuned: it starts with FAIL and stays off. */
  task void startDone() {
    error_t result = SUCCESS;
    atomic {
      control = C_NONE;
      if (state == S_OFF)
        result = FAIL;
    }
    signal SplitControl.startDone(result);
  }

  task void stopDone() {
    atomic control = C_NONE;
    signal SplitControl.stopDone(SUCCESS);
  }

  command error_t Init.init() {
    call CC1000Control.init();
    atomic {
      state = S_OFF;
#ifdef CC1K_NO_CCA
      ccaOff = TRUE;
#else
      ccaOff = FALSE;
#endif
    }
    return SUCCESS;
  }

  /* A frame that finds the channel busy CC1K_MAX_CONGESTIONS times in a row
   * (about a quarter of a second of traffic) is given up, with EBUSY, so
   * that a channel that never clears cannot hold its sender for ever. */
  void congestion() {
    if (sampling)
      call cancelRssi();
    sampling = FALSE;
    if (++congestions > CC1K_MAX_CONGESTIONS) {
      txPending = FALSE;
      call ByteRadio.giveUp();
      return;
    }
    backoff = (uint8_t)((call Random.rand16() & CC1K_CONGESTION_BACKOFF_MASK) + 1);
  }

  void scheduleNoiseSample() {
    call SquelchTimer.startOneShot(call CC1000Squelch.settled()
                                   ? CC1K_SQUELCH_INTERVAL_SLOW_MS : CC1K_SQUELCH_INTERVAL_FAST_MS);
  }

  /* Crystal, then bias, then the receiver, each given the settling time
   * the datasheet asks for. */
  command error_t SplitControl.start() {
    atomic {
      if (control != C_NONE)
        return EBUSY;
      if (state != S_OFF)
        return EALREADY;
      control = C_STARTING;
      if (!call CC1000Control.calibrated()) {
        post startDone();
        return SUCCESS;
      }
      state = S_IDLE;
      txPending = FALSE;
      sampling = FALSE;
    }
    call CC1000Control.coreOn();
    call BusyWait.wait(CC1K_CORE_SETTLE_US);
    call CC1000Control.biasOn();
    call BusyWait.wait(CC1K_BIAS_SETTLE_US);
    call CC1000Control.rxMode();
    atomic call ByteRadio.listen();
    scheduleNoiseSample();
    post startDone();
    return SUCCESS;
  }

  command error_t SplitControl.stop() {
    atomic {
      if (control != C_NONE || txPending)
        return EBUSY;
      if (state == S_OFF)
        return EALREADY;
      control = C_STOPPING;
      state = S_OFF;
      call rssiOff();
      sampling = FALSE;
      call ByteRadio.off();
      call CC1000Control.off();
    }
    call SquelchTimer.stop();
    post stopDone();
    return SUCCESS;
  }

  /* --- CSMA --------------------------------------------------------------- */

  event void ByteRadio.rts(message_t* msg) {
    atomic {
      txPending = TRUE;
      sampling = FALSE;
      congestions = 0;
      backoff = ccaOff ? 1
        : (uint8_t)((call Random.rand16() & CC1K_INITIAL_BACKOFF_MASK) + 1);
    }
  }

  void clearToSend() {
    state = S_TX;
    call ByteRadio.cts();
  }

  async event void ByteRadio.idleByte(bool preamble) {
    if (!txPending || state != S_IDLE)
      return;
    if (ccaOff) {
      clearToSend();
      return;
    }
    if (preamble) {
      congestion();
      return;
    }
    if (sampling || backoff == 0 || --backoff > 0)
      return;
    samples = 0;
    sampling = call RssiChannel.read() == SUCCESS;
    if (!sampling)
      backoff = 1;   /* the ADC is busy: try on the next byte */
  }

  async event void RssiChannel.readDone(error_t result, uint16_t reading) {
    if (!sampling)
      return;
    sampling = FALSE;
    if (!txPending || state != S_IDLE)
      return;
    if (result != SUCCESS) {
      backoff = 1;
      return;
    }
    if (reading > call CC1000Squelch.get()) {
      clearToSend();
      return;
    }
    if (++samples >= CC1K_MAX_RSSI_SAMPLES) {
      congestion();
      return;
    }
    sampling = call RssiChannel.read() == SUCCESS;
    if (!sampling)
      backoff = 1;
  }

  async event void ByteRadio.rx() {
    if (sampling)
      call cancelRssi();
    sampling = FALSE;
    state = S_RX;
  }

  /* A frame waiting through another's keeps what is left of its backoff,
   * so that motes that waited through the same frame do not all start
   * again from the same short window; one whose clear-channel reading the
   * frame interrupted backs off anew. */
  async event void ByteRadio.rxDone() {
    if (state != S_RX)
      return;
    state = S_IDLE;
    if (txPending && backoff == 0)
      congestion();
  }

  async event void ByteRadio.sendDone() {
    txPending = FALSE;
    state = S_IDLE;
  }

  /* --- noise floor -------------------------------------------------------- */

  event void SquelchTimer.fired() {
    atomic {
      if (state == S_IDLE && !sampling && !call ByteRadio.syncing())
        call RssiNoise.read();
    }
    scheduleNoiseSample();
  }

  task void adjustSquelch() {
    uint16_t reading;
    atomic reading = noiseReading;
    call CC1000Squelch.adjust(reading);
  }

  async event void RssiNoise.readDone(error_t result, uint16_t reading) {
    if (result != SUCCESS || state != S_IDLE)
      return;
    noiseReading = reading;
    post adjustSquelch();
  }

  async command error_t CsmaControl.enableCca() {
    atomic ccaOff = FALSE;
    return SUCCESS;
  }

  async command error_t CsmaControl.disableCca() {
    atomic ccaOff = TRUE;
    return SUCCESS;
  }

  default event void SplitControl.startDone(error_t error) { }
  default event void SplitControl.stopDone(error_t error) { }
}
