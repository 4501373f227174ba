interface ActiveMessageAddress {
  async command am_addr_t amAddress();
  async command void setAmAddress(am_addr_t a);
  async command am_group_t amGroup();
  async command void setAmGroup(am_group_t group);
  async event void changed();
}
