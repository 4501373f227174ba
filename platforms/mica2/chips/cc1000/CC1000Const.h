#ifndef CC1000CONST_H
#define CC1000CONST_H

/* The Chipcon CC1000 as the Mica2 uses it: register addresses and bits
 * (datasheet SWRS048), the frequency presets, and the timing and framing
 * constants of this radio stack. The simulator prices its radio from the
 * same presets (TX current by PA_POW), so on the host the table is an
 * ordinary const array. */

#include <stdint.h>
#ifdef __AVR__
#include <avr/pgmspace.h>
#define CC1K_PRESET_STORAGE PROGMEM
#else
#define CC1K_PRESET_STORAGE
#endif

enum {
  CC1K_MAIN = 0x00,
  CC1K_FREQ_2A = 0x01, CC1K_FREQ_1A = 0x02, CC1K_FREQ_0A = 0x03,
  CC1K_FREQ_2B = 0x04, CC1K_FREQ_1B = 0x05, CC1K_FREQ_0B = 0x06,
  CC1K_FSEP1 = 0x07, CC1K_FSEP0 = 0x08,
  CC1K_CURRENT = 0x09,
  CC1K_FRONT_END = 0x0A,
  CC1K_PA_POW = 0x0B,
  CC1K_PLL = 0x0C,
  CC1K_LOCK = 0x0D,
  CC1K_CAL = 0x0E,
  CC1K_MODEM2 = 0x0F, CC1K_MODEM1 = 0x10, CC1K_MODEM0 = 0x11,
  CC1K_MATCH = 0x12,
  CC1K_FSCTRL = 0x13,
  CC1K_TEST4 = 0x42,
};

/* MAIN */
enum {
  CC1K_RXTX = 7, CC1K_F_REG = 6, CC1K_RX_PD = 5, CC1K_TX_PD = 4,
  CC1K_FS_PD = 3, CC1K_CORE_PD = 2, CC1K_BIAS_PD = 1, CC1K_RESET_N = 0,
};

/* The MAIN values of each state: everything down; crystal only; crystal and
 * bias; receive on frequency A; transmit on frequency B. */
enum {
  CC1K_MAIN_POWER_DOWN = (1 << CC1K_RX_PD) | (1 << CC1K_TX_PD) | (1 << CC1K_FS_PD)
                       | (1 << CC1K_CORE_PD) | (1 << CC1K_BIAS_PD) | (1 << CC1K_RESET_N),
  CC1K_MAIN_RESET = (1 << CC1K_RX_PD) | (1 << CC1K_TX_PD) | (1 << CC1K_FS_PD) | (1 << CC1K_BIAS_PD),
  CC1K_MAIN_CORE_ON = CC1K_MAIN_RESET | (1 << CC1K_RESET_N),
  CC1K_MAIN_BIAS_ON = (1 << CC1K_RX_PD) | (1 << CC1K_TX_PD) | (1 << CC1K_FS_PD) | (1 << CC1K_RESET_N),
  CC1K_MAIN_RX = (1 << CC1K_TX_PD) | (1 << CC1K_RESET_N),
  CC1K_MAIN_TX = (1 << CC1K_RXTX) | (1 << CC1K_F_REG) | (1 << CC1K_RX_PD) | (1 << CC1K_RESET_N),
};

/* CAL: start, wait for lock, 6 iterations; COMPLETE reads back set. */
enum {
  CC1K_CAL_START = 7, CC1K_CAL_WAIT = 5, CC1K_CAL_COMPLETE = 3,
  CC1K_CAL_SETTING = (1 << CC1K_CAL_WAIT) | 6,
};

/* MODEM1: MLIMIT 3, LOCK_AVG_MODE, SETTLING 3, out of reset.
 * MODEM0: BAUDRATE 5, Manchester, XOSC_FREQ 1 (a 14.7456 MHz crystal):
 * 38.4 kBaud on air, 19.2 kbit/s of data, one byte every 416.7 us. */
enum {
  CC1K_MODEM1_SETTING = (3 << 5) | (1 << 3) | (3 << 1) | 1,
  CC1K_MODEM0_SETTING = (5 << 4) | (1 << 2) | 1,
  CC1K_FSCTRL_SETTING = 1,
  CC1K_TEST4_SETTING = 0x3F,   /* the datasheet's value for chip rates >= 38.4 kBaud */
};

/* The crystal, and the intermediate frequency the receiver's LO sits above
 * the channel. The synthesizer step is f_ref / 16384 with
 * f_ref = 14.7456 MHz / REFDIV, and 14745600 / 16384 = 900 exactly. */
#define CC1K_XTAL_HZ 14745600UL
#define CC1K_IF_HZ 150000UL
#define CC1K_FSK_SEPARATION_HZ 64000UL
/* The range of frequency words the synthesizer takes. */
#define CC1K_FREQ_MIN 4194304UL
#define CC1K_FREQ_MAX 16751615UL

/* Presets: the registers 0x01..0x0C, MATCH, the CURRENT values for receive
 * and transmit, and the output power, as the datasheet's application
 * tables give them for each band. */
enum {
  CC1K_433_002_MHZ = 0,
  CC1K_915_998_MHZ = 1,
  CC1K_434_845_MHZ = 2,
  CC1K_914_077_MHZ = 3,
  CC1K_315_178_MHZ = 4,
  CC1K_PRESETS = 5,
  CC1K_PRESET_REGS = 12,   /* FREQ_2A .. PLL */
};

#ifndef CC1K_DEFAULT_FREQ
#define CC1K_DEFAULT_FREQ CC1K_434_845_MHZ
#endif

typedef struct cc1k_preset {
  uint8_t regs[CC1K_PRESET_REGS];
  uint8_t match;
  uint8_t rxCurrent;
  uint8_t txCurrent;
} cc1k_preset_t;

/* FREQ_A, FREQ_B, FSEP, CURRENT (receive), FRONT_END, PA_POW, PLL; then
 * MATCH, and the CURRENT values for receive and transmit. Each preset's
 * receive channel is f_ref * (FREQ_A + 8192) / 16384 - 150 kHz, and its two
 * transmit tones sit 32 kHz either side of it. */
static const cc1k_preset_t CC1K_PRESET_TABLE[CC1K_PRESETS] CC1K_PRESET_STORAGE = {
  /* 433.002 MHz */
  { { 0x58, 0x00, 0x00, 0x57, 0xf6, 0x85, 0x03, 0x55, 0x44, 0x02, 0x0f, 0x60 }, 0x70, 0x44, 0x81 },
  /* 914.999 MHz (labelled 915.998 since TinyOS 1) */
  { { 0x7c, 0x00, 0x00, 0x7b, 0xf9, 0xae, 0x02, 0x38, 0x8c, 0x32, 0x80, 0x40 }, 0x10, 0x8c, 0xf3 },
  /* 434.845 MHz */
  { { 0x51, 0x00, 0x00, 0x50, 0xf7, 0x4f, 0x03, 0x0e, 0x44, 0x02, 0x0f, 0x58 }, 0x70, 0x44, 0x81 },
  /* 914.077 MHz */
  { { 0x5c, 0xe0, 0x00, 0x5c, 0xdb, 0x42, 0x01, 0xaa, 0x8c, 0x32, 0x80, 0x30 }, 0x10, 0x8c, 0xf3 },
  /* 315.179 MHz */
  { { 0x45, 0x60, 0x00, 0x45, 0x55, 0xbb, 0x03, 0x9c, 0x80, 0x02, 0x0f, 0x68 }, 0x70, 0x80, 0x81 },
};

/* The PA_POW a build transmits at until CC1000Control.setRFPower changes it:
 * CC1K_DEF_RFPOWER when the build gives one, else the default preset's. */
static inline uint8_t cc1k_default_power(void)
{
#if defined(CC1K_DEF_RFPOWER)
  return CC1K_DEF_RFPOWER;
#elif defined(__AVR__)
  return pgm_read_byte(&CC1K_PRESET_TABLE[CC1K_DEFAULT_FREQ].regs[CC1K_PA_POW - CC1K_FREQ_2A]);
#else
  return CC1K_PRESET_TABLE[CC1K_DEFAULT_FREQ].regs[CC1K_PA_POW - CC1K_FREQ_2A];
#endif
}

/* Byte-level framing and timing of this stack, in radio bytes (416.7 us)
 * unless stated. */
enum {
  CC1K_PREAMBLE_BYTE = 0xAA,
  CC1K_PREAMBLE_LENGTH = 6,
  CC1K_VALID_PRECURSOR = 2,     /* preamble bytes heard before looking for sync */
  CC1K_SYNC_SEARCH_BYTES = 6,   /* bytes to find the sync word in */
  CC1K_SYNC_WORD = 0x33CC,
  CC1K_FLUSH_BYTES = 3,         /* sent after the CRC, so the CRC leaves the chip whole */
  CC1K_ACK_LENGTH = 16,         /* an ack on air: padding, then the ack pattern */
  CC1K_ACK_WORD = 0xBA83,
  CC1K_ACK_SEARCH_BYTES = 18,
  CC1K_HEADER_BYTES = 7,        /* dest 2, source 2, length, group, type */

  CC1K_CORE_SETTLE_US = 2000,   /* crystal start-up */
  CC1K_BIAS_SETTLE_US = 200,
  CC1K_RX_SETTLE_US = 125,
  CC1K_TX_SETTLE_US = 250,
  CC1K_PA_SETTLE_US = 20,
  CC1K_CAL_MAX_POLLS = 3000,    /* 250 cycles a poll: about 100 ms, then give up */
};

/* CSMA and noise floor. RSSI readings are ADC counts: a higher reading is a
 * weaker signal. The channel is clear when a reading is above the clear
 * threshold, which follows the noise floor, CC1K_SQUELCH_BUFFER counts
 * below it. */
enum {
  CC1K_INITIAL_BACKOFF_MASK = 0x1F,    /* 1..32 bytes */
  CC1K_CONGESTION_BACKOFF_MASK = 0x0F, /* 1..16 bytes */
  CC1K_MAX_RSSI_SAMPLES = 5,
  CC1K_MAX_CONGESTIONS = 64,
  CC1K_SQUELCH_INIT = 0x120,
  CC1K_SQUELCH_BUFFER = 12,
  CC1K_SQUELCH_TABLE_SIZE = 9,
  CC1K_SQUELCH_SETTLED_COUNT = 20,
  CC1K_SQUELCH_INTERVAL_FAST_MS = 128,
  CC1K_SQUELCH_INTERVAL_SLOW_MS = 2560,
};

/* metadataBits */
enum {
  CC1K_ACKED = 1 << 0,
};

#endif
