/* Forced into the C compile of the generated app.c: nesC emits only the
 * declarations the nesC source itself uses, but -fnesc-simulate indexes every
 * module variable by this one. */
extern unsigned short sim_current_node;   /* uint16_t; app.c has its own copy of the typedefs */
