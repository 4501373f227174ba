/* Forced into the compile of a nesC program's generated app.c for the serial
 * harness: every variable it defines goes into sections of its own, so that
 * the harness can put the program back in its load-time state before each
 * input (a simulated mote's module variables are plain C globals). */
#pragma clang section bss = "fuzz_app_bss" data = "fuzz_app_data"
