/* Build-time VE planner; see ve_plan.h. Host C99, uses stdio only to write
 * the header. */
#include "ve_plan.h"

#include <ctype.h>
#include <string.h>

static uint8_t bit(uint8_t i)
{
  return (uint8_t)(1u << i);
}

/* Fill edges that eliminating v now would add: pairs of v's remaining
 * neighbours that are not yet adjacent. Each pair is seen from both ends,
 * hence the halving. */
static uint8_t fill_in(const uint8_t *g, uint8_t v)
{
  uint8_t nb = g[v], count = 0, i;
  for (i = 0; i < VE_MAX_AGENTS; i++)
    if (nb & bit(i))
      count = (uint8_t)(count + ve_popcount((uint8_t)(nb & ~g[i] & ~bit(i))));
  return (uint8_t)(count / 2);
}

/* Agents reachable from start. */
static uint8_t component_of(uint8_t n, const uint8_t *adj, uint8_t start)
{
  uint8_t seen = bit(start), grown = 1, i;
  while (grown) {
    grown = 0;
    for (i = 0; i < n; i++)
      if ((seen & bit(i)) && (adj[i] & (uint8_t)~seen)) {
        seen |= adj[i];
        grown = 1;
      }
  }
  return seen;
}

int ve_plan(uint8_t n, const uint8_t *adj, ve_plan_t *plan)
{
  ve_plan_t p;
  uint8_t g[VE_MAX_AGENTS]; /* the graph still to eliminate, with fill edges */
  uint8_t done = 0, k = 0, i, j;

  if (!adj || !plan || n < 1 || n > VE_MAX_AGENTS)
    return -1;
  for (i = 0; i < n; i++) {
    if ((adj[i] & bit(i)) || (n < VE_MAX_AGENTS && (adj[i] >> n)))
      return -1;
    for (j = 0; j < n; j++)
      if (((adj[i] >> j) & 1u) != ((adj[j] >> i) & 1u))
        return -1;
  }

  memset(&p, 0, sizeof p);
  p.n = n;
  p.actions = VE_ACTIONS;
  memcpy(p.adj, adj, n);
  memcpy(g, adj, n);

  /* One whole component after another (in order of their lowest ids), so
   * each one's last eliminated agent is its root. */
  while (k < n) {
    uint8_t first = 0, comp, left;
    while (done & bit(first))
      first++;
    comp = component_of(n, adj, first);
    for (left = ve_popcount(comp); left > 0; left--) {
      uint8_t best = VE_NO_AGENT, best_fill = 0, best_deg = 0;
      for (i = 0; i < n; i++) {
        uint8_t f, d;
        if (!(comp & bit(i)) || (done & bit(i)))
          continue;
        f = fill_in(g, i);
        d = ve_popcount(g[i]);
        /* Scanning ids upwards and replacing only on strict improvement
         * leaves the lowest id among equals. */
        if (best == VE_NO_AGENT || f < best_fill || (f == best_fill && d < best_deg)) {
          best = i;
          best_fill = f;
          best_deg = d;
        }
      }
      /* Its remaining neighbours are exactly the agents its message will
       * range over; connect them and take it out of the graph. */
      p.scope[best] = g[best];
      for (i = 0; i < n; i++)
        if (g[best] & bit(i))
          g[i] = (uint8_t)((g[i] | g[best]) & ~bit(i) & ~bit(best));
      g[best] = 0;
      done |= bit(best);
      p.order[k] = best;
      p.position[best] = k;
      k++;
      if (left == 1) {
        p.roots |= bit(best);
        for (i = 0; i < n; i++)
          if (comp & bit(i))
            p.component[i] = best;
      }
    }
  }

  for (i = 0; i < n; i++) {
    uint8_t later = 0, w = ve_popcount(p.scope[i]);
    p.recipient[i] = VE_NO_AGENT;
    for (j = 0; j < n; j++) {
      if (p.position[j] > p.position[i])
        later |= bit(j);
      if ((p.scope[i] & bit(j)) &&
          (p.recipient[i] == VE_NO_AGENT || p.position[j] < p.position[p.recipient[i]]))
        p.recipient[i] = j;
    }
    p.owned_edges[i] = (uint8_t)(adj[i] & later);
    if (p.recipient[i] != VE_NO_AGENT)
      p.senders[p.recipient[i]] |= bit(i);
    if (w > p.width)
      p.width = w;
  }
  /* actions^width; with VE_ACTIONS^8 beyond 32 bits it sticks at the top. */
  p.max_table = 1;
  for (i = 0; i < p.width; i++)
    p.max_table = p.max_table > UINT32_MAX / p.actions ? UINT32_MAX : p.max_table * p.actions;

  *plan = p;
  return 0;
}

/* mode 0: decimal, 1: hex byte, 2: decimal with VE_NO_AGENT as 0xFF. */
static void write_list(FILE *f, const char *prefix, const char *name, const uint8_t *v,
                       uint8_t n, int mode)
{
  uint8_t i;
  fprintf(f, "#define %s_%s {", prefix, name);
  for (i = 0; i < n; i++) {
    fputs(i ? ", " : " ", f);
    if (mode == 1 || (mode == 2 && v[i] == VE_NO_AGENT))
      fprintf(f, "0x%02X", (unsigned)v[i]);
    else
      fprintf(f, "%u", (unsigned)v[i]);
  }
  fputs(" }\n", f);
}

/* A mask as a readable set, "{0,2,3}", for the comment block. */
static const char *mask_text(char *buf, uint8_t n, uint8_t m)
{
  char *s = buf;
  uint8_t i;
  *s++ = '{';
  for (i = 0; i < n; i++)
    if (m & bit(i)) {
      if (s[-1] != '{')
        *s++ = ',';
      *s++ = (char)('0' + i);
    }
  *s++ = '}';
  *s = '\0';
  return buf;
}

int ve_plan_write_header(FILE *f, const ve_plan_t *plan, const char *prefix)
{
  const char *c;
  char b1[24], b2[24], b3[24];
  uint8_t i, n;

  if (!f || !plan || !prefix || plan->n < 1 || plan->n > VE_MAX_AGENTS)
    return -1;
  if (!isalpha((unsigned char)prefix[0]) && prefix[0] != '_')
    return -1;
  for (c = prefix; *c; c++)
    if (!isalnum((unsigned char)*c) && *c != '_')
      return -1;
  n = plan->n;

  fprintf(f, "/* Variable-elimination plan written by ve_plan_write_header; do not edit.\n"
             " * Arrays are indexed by agent id, except %s_ORDER (by elimination step).\n"
             " * Masks: bit i = agent i. A table over a scope has %s_ACTIONS^|scope|\n"
             " * entries, lowest agent id least significant (VariableElimination.h).\n"
             " *\n"
             " * agent  pos  scope      recipient  senders            owns edges to\n",
          prefix, prefix);
  for (i = 0; i < n; i++) {
    char r[8];
    if (plan->recipient[i] == VE_NO_AGENT)
      strcpy(r, "root");
    else
      sprintf(r, "%u", (unsigned)plan->recipient[i]);
    fprintf(f, " * %5u  %3u  %-9s  %-9s  %-17s  %s\n", (unsigned)i, (unsigned)plan->position[i],
            mask_text(b1, n, plan->scope[i]), r, mask_text(b2, n, plan->senders[i]),
            mask_text(b3, n, plan->owned_edges[i]));
  }
  fprintf(f, " */\n");
  fprintf(f, "#ifndef %s_VE_PLAN_H\n#define %s_VE_PLAN_H\n\n", prefix, prefix);
  fprintf(f, "#define %s_N %u\n", prefix, (unsigned)n);
  fprintf(f, "#define %s_ACTIONS %u\n", prefix, (unsigned)plan->actions);
  write_list(f, prefix, "ADJ", plan->adj, n, 1);
  write_list(f, prefix, "ORDER", plan->order, n, 0);
  write_list(f, prefix, "POSITION", plan->position, n, 0);
  write_list(f, prefix, "SCOPE", plan->scope, n, 1);
  write_list(f, prefix, "RECIPIENT", plan->recipient, n, 2);
  write_list(f, prefix, "SENDERS", plan->senders, n, 1);
  write_list(f, prefix, "OWNED_EDGES", plan->owned_edges, n, 1);
  write_list(f, prefix, "COMPONENT", plan->component, n, 0);
  fprintf(f, "#define %s_ROOTS 0x%02X\n", prefix, (unsigned)plan->roots);
  fprintf(f, "#define %s_WIDTH %u\n", prefix, (unsigned)plan->width);
  fprintf(f, "#define %s_MAX_TABLE %lu\n", prefix, (unsigned long)plan->max_table);
  fprintf(f, "\n#endif\n");
  return (fflush(f) != 0 || ferror(f)) ? -1 : 0;
}
