/* Build-time planner for variable elimination (host only).
 *
 * From a coordination graph it chooses the elimination order and derives what
 * each agent needs at run time (VariableElimination.h): its scope, the agent
 * it sends its message to, the agents it hears from, and which edge tables it
 * owns. ve_plan_write_header emits the plan as C initialisers for firmware.
 */
#ifndef DRL_VE_PLAN_H
#define DRL_VE_PLAN_H

#include <stdint.h>
#include <stdio.h>

#include "VariableElimination.h"

typedef struct {
  uint8_t n;                            /* agents 0 .. n-1 */
  uint8_t actions;                      /* VE_ACTIONS the planner was built with */
  uint8_t adj[VE_MAX_AGENTS];           /* the coordination graph it was given */
  uint8_t order[VE_MAX_AGENTS];         /* order[k]: the agent eliminated k-th */
  uint8_t position[VE_MAX_AGENTS];      /* position[i]: k with order[k] == i */
  uint8_t scope[VE_MAX_AGENTS];         /* agents i's message ranges over */
  uint8_t recipient[VE_MAX_AGENTS];     /* agent of scope[i] eliminated next; VE_NO_AGENT for a root */
  uint8_t senders[VE_MAX_AGENTS];       /* agents whose recipient is i */
  uint8_t owned_edges[VE_MAX_AGENTS];   /* other endpoints of the edges i owns */
  uint8_t component[VE_MAX_AGENTS];     /* root of i's connected component */
  uint8_t roots;                        /* one agent per component: its last eliminated */
  uint8_t width;                        /* max |scope[i]| */
  uint32_t max_table;                   /* actions^width: entries of the largest message */
} ve_plan_t;

/* Plans VE for n agents with symmetric adjacency bitmasks adj[0 .. n-1].
 * Components are eliminated one after the other, in order of their lowest
 * agent id; inside a component the agent eliminated next is the one whose
 * elimination adds the fewest fill edges, ties broken by fewest remaining
 * neighbours, then lowest id. Each edge is owned by its endpoint eliminated
 * first. Returns 0, or -1 (plan untouched) if n is not in 1..VE_MAX_AGENTS,
 * adj or plan is NULL, or adj has a self loop, an asymmetric pair or a bit
 * at or above n. */
int ve_plan(uint8_t n, const uint8_t *adj, ve_plan_t *plan);

/* Writes the plan as C preprocessor definitions named <prefix>_..., e.g.
 * <prefix>_ORDER { ... } for an initialiser, and <prefix>_WIDTH / _MAX_TABLE
 * to size tables. The text depends on the plan only. prefix must be a C
 * identifier. Returns 0, or -1 on a bad argument or a write error. */
int ve_plan_write_header(FILE *f, const ve_plan_t *plan, const char *prefix);

#endif
