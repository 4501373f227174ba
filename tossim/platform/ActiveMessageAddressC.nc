/* In the simulator a mote's AM address defaults to its simulator id, and
 * its group to TOS_AM_GROUP (module initialisers do not run there). */
module ActiveMessageAddressC @safe() {
  provides interface ActiveMessageAddress;
  provides async command am_addr_t amAddress();
  provides async command void setAmAddress(am_addr_t a);
}
implementation {
  bool addrSet;
  bool groupSet;
  am_addr_t addr;
  am_group_t group;

  async command am_addr_t ActiveMessageAddress.amAddress() { return call amAddress(); }
  async command am_group_t ActiveMessageAddress.amGroup() { return groupSet ? group : TOS_AM_GROUP; }
  async command void ActiveMessageAddress.setAddress(am_group_t g, am_addr_t a) {
    group = g;
    groupSet = TRUE;
    addr = a;
    addrSet = TRUE;
    signal ActiveMessageAddress.changed();
  }

  async command am_addr_t amAddress() { return addrSet ? addr : TOS_NODE_ID; }
  async command void setAmAddress(am_addr_t a) {
    addr = a;
    addrSet = TRUE;
    signal ActiveMessageAddress.changed();
  }

  default async event void ActiveMessageAddress.changed() { }
}
