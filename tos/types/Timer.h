#ifndef TIMER_H
#define TIMER_H

/* TEP 102 precision tags: all units are binary (1024 ms per second). */
typedef struct { int notUsed; } TMilli;
typedef struct { int notUsed; } TSecond;
typedef struct { int notUsed; } T32khz;
typedef struct { int notUsed; } TMicro;

#define UQ_TIMER_MILLI "HilTimerMilliC.Timer"

#endif
