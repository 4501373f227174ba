#include "Timer.h"

interface Counter<precision_tag, size_type> {
  async command size_type get();
  async command bool isOverflowPending();
  async command void clearOverflow();
  async event void overflow();
}
