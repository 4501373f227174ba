#include "Serial.h"

configuration SerialActiveMessageC {
  provides {
    interface SplitControl;
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface Packet;
    interface AMPacket;
    interface PacketAcknowledgements;
  }
}
implementation {
  components SerialActiveMessageP as AM, SerialP, HdlcTranslateP, PlatformSerialC,
    new AMHeaderP(FALSE) as Header, ActiveMessageAddressC;

  SplitControl = SerialP;
  AMSend = AM;
  Receive = AM;
  Packet = Header;
  AMPacket = Header;
  PacketAcknowledgements = AM;

  AM.SerialFrame -> SerialP;
  AM.Packet -> Header;
  Header.ActiveMessageAddress -> ActiveMessageAddressC;
  SerialP.HdlcStream -> HdlcTranslateP;
  SerialP.UartStream -> PlatformSerialC;
  SerialP.UartControl -> PlatformSerialC;
  HdlcTranslateP.UartStream -> PlatformSerialC;
}
