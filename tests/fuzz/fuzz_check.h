/* What every harness here uses to state a property: a failed check prints
 * what was wrong and aborts, which libFuzzer reports as a crash and saves
 * the input that caused it. */
#ifndef FUZZ_CHECK_H
#define FUZZ_CHECK_H

#include <stdio.h>
#include <stdlib.h>

#define FUZZ_CHECK(cond, ...)                                                    \
  do {                                                                           \
    if (!(cond)) {                                                               \
      fprintf(stderr, "\nfuzz property failed at %s:%d: %s\n  ", __FILE__,       \
              __LINE__, #cond);                                                  \
      fprintf(stderr, __VA_ARGS__);                                              \
      fputc('\n', stderr);                                                       \
      abort();                                                                   \
    }                                                                            \
  } while (0)

#endif
