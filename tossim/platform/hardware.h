#ifndef HARDWARE_H
#define HARDWARE_H

/* The simulator runs one event at a time on one thread: an atomic section
 * has nothing to exclude. */
typedef uint8_t __nesc_atomic_t;

inline __nesc_atomic_t __nesc_atomic_start(void) @spontaneous() { return 0; }
inline void __nesc_atomic_end(__nesc_atomic_t reenable) @spontaneous() { }
inline void __nesc_enable_interrupt(void) { }
inline void __nesc_disable_interrupt(void) { }

#endif
