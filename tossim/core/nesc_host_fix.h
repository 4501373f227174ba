/* Forced ahead of every header when nesc1 parses host (simulator) code:
 * glibc 2.36 declares _Float128 functions nesc1 cannot parse, and its
 * __attr_dealloc(fclose, 1) names fclose before declaring it. Both only
 * decorate prototypes, so dropping them changes no code. */
#ifndef NESC_HOST_FIX_H
#define NESC_HOST_FIX_H
#define _Float128 double
#define __attr_dealloc(dealloc, argno)
#define __attr_dealloc_free
#include <sys/cdefs.h>
#undef __attr_dealloc
#define __attr_dealloc(dealloc, argno)
#undef __attr_dealloc_free
#define __attr_dealloc_free
#endif
