module SerialStartP @safe() {
  uses interface Boot;
  uses interface SplitControl;
}
implementation {
  event void Boot.booted() { call SplitControl.start(); }
  event void SplitControl.startDone(error_t error) { }
  event void SplitControl.stopDone(error_t error) { }
}
