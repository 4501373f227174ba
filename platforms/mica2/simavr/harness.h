/* What the two Mica2 harnesses (mica2-run, mica2-net) share as programs: how
 * they end on an error, one line on stderr naming the program. */
#ifndef HARNESS_H
#define HARNESS_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* "PROG: message", with " (try PROG --help)" for a usage error, then exit. */
static void harness_vdie(const char *prog, int status, int usage, const char *fmt, va_list ap)
	__attribute__((noreturn));

static void harness_vdie(const char *prog, int status, int usage, const char *fmt, va_list ap)
{
	fprintf(stderr, "%s: ", prog);
	vfprintf(stderr, fmt, ap);
	if (usage)
		fprintf(stderr, " (try %s --help)", prog);
	fputc('\n', stderr);
	exit(status);
}

#endif
