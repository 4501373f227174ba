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
    ActiveMessageAddressC;

  SplitControl = SerialP;
  AMSend = AM;
  Receive = AM;
  Packet = AM;
  AMPacket = AM;
  PacketAcknowledgements = AM;

  AM.SerialFrame -> SerialP;
  AM.ActiveMessageAddress -> ActiveMessageAddressC;
  SerialP.HdlcStream -> HdlcTranslateP;
  SerialP.UartStream -> PlatformSerialC;
  SerialP.UartControl -> PlatformSerialC;
  HdlcTranslateP.UartStream -> PlatformSerialC;
}
