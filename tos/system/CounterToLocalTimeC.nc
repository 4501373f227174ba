generic module CounterToLocalTimeC(typedef precision_tag) @safe() {
  provides interface LocalTime<precision_tag>;
  uses interface Counter<precision_tag, uint32_t>;
}
implementation {
  async command uint32_t LocalTime.get() { return call Counter.get(); }
  async event void Counter.overflow() { }
}
