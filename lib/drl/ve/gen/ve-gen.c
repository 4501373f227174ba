/* ve-gen PREFIX MASK... [-o OUT.h]: the variable-elimination plan of a
 * coordination graph given as one adjacency bitmask per agent (as
 * lightgrid-gen writes LG_SETTING_NEIGHBOURS), written as C definitions for
 * firmware (ve_plan_write_header). */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ve_plan.h"

int main(int argc, char **argv)
{
  const char *prefix = NULL, *out_path = NULL;
  uint8_t adj[VE_MAX_AGENTS];
  int n = 0;
  ve_plan_t plan;
  FILE *out = stdout;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
      out_path = argv[++i];
    } else if (!prefix) {
      prefix = argv[i];
    } else {
      char *end;
      long v = strtol(argv[i], &end, 0);
      if (*end || end == argv[i] || v < 0 || v > 255 || n == VE_MAX_AGENTS) {
        fprintf(stderr, "ve-gen: '%s' is not an adjacency mask (0..255, at most %d)\n", argv[i],
                VE_MAX_AGENTS);
        return 2;
      }
      adj[n++] = (uint8_t)v;
    }
  }
  if (!prefix || n == 0) {
    fprintf(stderr, "usage: ve-gen PREFIX MASK... [-o OUT.h]\n");
    return 2;
  }
  if (ve_plan((uint8_t)n, adj, &plan)) {
    fprintf(stderr, "ve-gen: the masks are not a symmetric graph without self loops\n");
    return 1;
  }
  if (out_path && !(out = fopen(out_path, "w"))) {
    perror(out_path);
    return 1;
  }
  if (ve_plan_write_header(out, &plan, prefix) || (out != stdout && fclose(out))) {
    fprintf(stderr, "ve-gen: cannot write the plan\n");
    return 1;
  }
  return 0;
}
