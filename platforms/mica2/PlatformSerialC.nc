/* The serial port TinyOS's serial stack uses on a Mica2: UART0. Its baud
 * rate is set at software init; it runs from StdControl.start. */
configuration PlatformSerialC {
  provides interface StdControl;
  provides interface UartStream;
  provides interface UartByte;
}
implementation {
  components Atm128Uart0P, MainC;

  MainC.SoftwareInit -> Atm128Uart0P;
  StdControl = Atm128Uart0P;
  UartStream = Atm128Uart0P;
  UartByte = Atm128Uart0P;
}
