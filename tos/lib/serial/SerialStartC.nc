/* Wire this in to have the serial stack started at boot. */
configuration SerialStartC { }
implementation {
  components SerialActiveMessageC, MainC, SerialStartP;

  SerialStartP.Boot -> MainC;
  SerialStartP.SplitControl -> SerialActiveMessageC;
}
