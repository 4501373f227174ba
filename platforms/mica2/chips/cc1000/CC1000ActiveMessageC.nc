#include "CC1000Const.h"

/* The CC1000 radio stack, top to bottom:
 *
 *   CC1000ActiveMessageP   AM types, acks as TEP 116 has them (AMHeaderP: addresses)
 *   CC1000CsmaP            power, backoff, clear-channel assessment, noise floor
 *   CC1000SendReceiveP     frames byte by byte in the SPI interrupt
 *   CC1000ControlP         tuning, calibration, power states
 *   HplCC1000P             configuration bus    HplCC1000SpiP   data bytes
 *   HplCC1000RssiP         RSSI on ADC0
 */
configuration CC1000ActiveMessageC {
  provides {
    interface SplitControl;
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface Receive as Snoop[am_id_t id];
    interface Packet;
    interface AMPacket;
    interface PacketAcknowledgements;
    interface CsmaControl;
  }
}
implementation {
  components CC1000ActiveMessageP as AM, CC1000CsmaP as Csma, CC1000SendReceiveP as Engine,
    CC1000ControlP as Control, CC1000SquelchP as Squelch,
    HplCC1000P, HplCC1000SpiP, HplCC1000RssiP, BusyWaitMicroC,
    new AMHeaderP(TRUE) as Header, CC1000BackoffRandomP as BackoffRandom,
    new TimerMilliC() as SquelchTimer,
    ActiveMessageAddressC, MainC;

  enum {
    RSSI_CHANNEL = unique("CC1000.Rssi"),
    RSSI_NOISE = unique("CC1000.Rssi"),
    RSSI_RX = unique("CC1000.Rssi"),
  };

  SplitControl = Csma;
  CsmaControl = Csma;
  AMSend = AM;
  Receive = AM.Receive;
  Snoop = AM.Snoop;
  Packet = Header;
  AMPacket = Header;
  PacketAcknowledgements = AM;

  MainC.SoftwareInit -> Engine;
  MainC.SoftwareInit -> Squelch;
  MainC.SoftwareInit -> Csma;
  /* The backoffs draw from a generator of their own (CC1000BackoffRandomP). */
  MainC.SoftwareInit -> BackoffRandom;

  AM.SubSend -> Engine;
  AM.SubReceive -> Engine;
  AM.Packet -> Header;
  AM.AMPacket -> Header;
  Header.ActiveMessageAddress -> ActiveMessageAddressC;

  Csma.ByteRadio -> Engine;
  Csma.CC1000Control -> Control;
  Csma.CC1000Squelch -> Squelch;
  Csma.Random -> BackoffRandom;
  Csma.SquelchTimer -> SquelchTimer;
  Csma.BusyWait -> BusyWaitMicroC;
  Csma.RssiChannel -> HplCC1000RssiP.Rssi[RSSI_CHANNEL];
  Csma.RssiNoise -> HplCC1000RssiP.Rssi[RSSI_NOISE];
  Csma.cancelRssi -> HplCC1000RssiP.cancel;
  Csma.rssiOff -> HplCC1000RssiP.off;

  Engine.HplCC1000Spi -> HplCC1000SpiP;
  Engine.CC1000Control -> Control;
  Engine.ActiveMessageAddress -> ActiveMessageAddressC;
  Engine.RssiRx -> HplCC1000RssiP.Rssi[RSSI_RX];

  Control.HplCC1000 -> HplCC1000P;
  Control.BusyWait -> BusyWaitMicroC;
}
