/* The mote's AM address and group, with TinyOS 2.1.2's signature: one
 * command sets both (group first), and changed follows every setting. */
interface ActiveMessageAddress {
  async command am_addr_t amAddress();
  async command am_group_t amGroup();
  async command void setAddress(am_group_t group, am_addr_t addr);
  async event void changed();
}
