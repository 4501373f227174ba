#include "Auth.h"

/* Authenticated active messages over a platform's radio AM layer: the same
 * interfaces as ActiveMessageC, with payloads AUTH_TRAILER_BYTES shorter.
 * A platform's ActiveMessageC puts it on top of its radio when the build
 * defines AM_AUTH:
 *
 *   Auth.SubSend -> Radio.AMSend;  Auth.SubReceive -> Radio.Receive;
 *   Auth.SubSnoop -> Radio.Snoop;  Auth.SubPacket -> Radio;  Auth.AMPacket -> Radio;
 */
configuration AuthActiveMessageC {
  provides {
    interface AMSend[am_id_t id];
    interface Receive[am_id_t id];
    interface Receive as Snoop[am_id_t id];
    interface Packet;
    interface AuthStats;
  }
  uses {
    interface AMSend as SubSend[am_id_t id];
    interface Receive as SubReceive[am_id_t id];
    interface Receive as SubSnoop[am_id_t id];
    interface Packet as SubPacket;
    interface AMPacket;
  }
}
implementation {
  components AuthActiveMessageP as Auth, InternalFlashC, MainC;

  MainC.SoftwareInit -> Auth;
  Auth.InternalFlash -> InternalFlashC;

  AMSend = Auth;
  Receive = Auth.Receive;
  Snoop = Auth.Snoop;
  Packet = Auth;
  AuthStats = Auth;
  Auth.SubSend = SubSend;
  Auth.SubReceive = SubReceive;
  Auth.SubSnoop = SubSnoop;
  Auth.SubPacket = SubPacket;
  Auth.AMPacket = AMPacket;
}
