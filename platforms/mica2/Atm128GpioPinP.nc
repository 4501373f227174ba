#include "hardware.h"

/* One ATmega128 port pin as a GeneralIO. The port, direction and input
 * registers are given by data-space address (see hardware.h), so every
 * command compiles to one or two instructions. The ATmega128 has no
 * write-to-PIN toggle, so toggle is a read-modify-write of PORT and runs
 * atomically. */
generic module Atm128GpioPinP(uint16_t port_addr, uint16_t ddr_addr, uint16_t pin_addr,
                              uint8_t bit) @safe() {
  provides interface GeneralIO;
}
implementation {
#define PORT_REG ATM128_REG(port_addr)
#define DDR_REG ATM128_REG(ddr_addr)
#define PIN_REG ATM128_REG(pin_addr)

  async command void GeneralIO.set() { atomic PORT_REG |= 1 << bit; }
  async command void GeneralIO.clr() { atomic PORT_REG &= ~(1 << bit); }
  async command void GeneralIO.toggle() { atomic PORT_REG ^= 1 << bit; }
  async command bool GeneralIO.get() { return (PIN_REG >> bit) & 1; }
  async command void GeneralIO.makeInput() { atomic DDR_REG &= ~(1 << bit); }
  async command bool GeneralIO.isInput() { return !((DDR_REG >> bit) & 1); }
  async command void GeneralIO.makeOutput() { atomic DDR_REG |= 1 << bit; }
  async command bool GeneralIO.isOutput() { return (DDR_REG >> bit) & 1; }

#undef PORT_REG
#undef DDR_REG
#undef PIN_REG
}
