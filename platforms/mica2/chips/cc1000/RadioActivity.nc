/* The radio's power state, signalled by its driver right after it has told
 * the chip to change state (from any context; interrupts may be off): what
 * a meter of the radio's transmit and receive time (the Mica2's
 * ActivityTimeC) needs. state is one of the RADIO_ACTIVITY_* values of
 * RadioActivity.h: receiving (listening included), transmitting, or
 * neither (powered down, or only crystal, bias or synthesizer on). */
#include "RadioActivity.h"

interface RadioActivity {
  async event void changed(uint8_t state);
}
