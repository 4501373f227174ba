#include "hardware.h"

/* TEP 107: the boot sequence. Applications wire Boot; components that need
 * initialising before Boot.booted wire themselves to SoftwareInit. */
configuration MainC {
  provides interface Boot;
  uses interface Init as SoftwareInit;
}
implementation {
  components PlatformC, RealMainP, TinySchedulerC;

  RealMainP.Scheduler -> TinySchedulerC;
  RealMainP.PlatformInit -> PlatformC;

  SoftwareInit = RealMainP.SoftwareInit;
  Boot = RealMainP;
}
