#include "hardware.h"

/* The simulator's boot sequence: the C core boots each mote by calling
 * sim_main_start_mote() in that mote's context. */
configuration MainC {
  provides interface Boot;
  uses interface Init as SoftwareInit;
}
implementation {
  components PlatformC, SimMainP, TinySchedulerC;

  SimMainP.Scheduler -> TinySchedulerC;
  SimMainP.PlatformInit -> PlatformC;

  SoftwareInit = SimMainP.SoftwareInit;
  Boot = SimMainP;
}
