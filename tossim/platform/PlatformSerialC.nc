configuration PlatformSerialC {
  provides interface StdControl;
  provides interface UartStream;
  provides interface UartByte;
}
implementation {
  components SimUartP, MainC;

  MainC.SoftwareInit -> SimUartP;
  StdControl = SimUartP;
  UartStream = SimUartP;
  UartByte = SimUartP;
}
