/* The mote's AM address and group. `addr` is an initialised global so that the
 * install step can patch it in the image (tos-set-symbols convention). The
 * bare amAddress/setAmAddress commands are kept beside the interface, as in
 * TinyOS 2.1.2, for components that only need the address. */
module ActiveMessageAddressC @safe() {
  provides interface ActiveMessageAddress;
  provides async command am_addr_t amAddress();
  provides async command void setAmAddress(am_addr_t a);
}
implementation {
  am_addr_t addr = TOS_AM_ADDRESS;
  am_group_t group = TOS_AM_GROUP;

  async command am_addr_t ActiveMessageAddress.amAddress() { return call amAddress(); }
  async command am_group_t ActiveMessageAddress.amGroup() { atomic return group; }
  async command void ActiveMessageAddress.setAddress(am_group_t g, am_addr_t a) {
    atomic {
      group = g;
      addr = a;
    }
    signal ActiveMessageAddress.changed();
  }

  async command am_addr_t amAddress() { atomic return addr; }
  async command void setAmAddress(am_addr_t a) {
    atomic addr = a;
    signal ActiveMessageAddress.changed();
  }

  default async event void ActiveMessageAddress.changed() { }
}
