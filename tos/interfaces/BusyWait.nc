#include "Timer.h"

interface BusyWait<precision_tag, size_type> {
  async command void wait(size_type dt);
}
