#ifndef HARDWARE_H
#define HARDWARE_H

/* Mica2: an ATmega128L on a 7.3728 MHz crystal, with a 32.768 kHz watch
 * crystal on TOSC1/TOSC2 that clocks Timer0 asynchronously. */

#include <avr/io.h>
#include <avr/interrupt.h>
#include <util/delay_basic.h>

/* The real clock. TinyOS 2 compiles the mica family as "8 MHz" and measures
 * the crystal at boot; this platform knows its crystal, so the UART divisor
 * and the busy waits below are constants. */
#define MICA2_CPU_HZ 7372800UL
#define MICA2_32KHZ_HZ 32768UL

/* UART0, the serial link to the MIB510: 57600 8N1 in double-speed mode,
 * UBRR0 = f / (8 * baud) - 1 = 15, which is exact for this crystal. */
#define PLATFORM_BAUDRATE 57600UL
#define MICA2_UBRR0 (MICA2_CPU_HZ / (8UL * PLATFORM_BAUDRATE) - 1)

/* Data-space addresses (I/O address + 0x20) of the ports, for the generic
 * pin component, whose parameters must be plain integer constants. */
enum {
  ATM128_PINA = 0x39, ATM128_DDRA = 0x3A, ATM128_PORTA = 0x3B,
  ATM128_PINB = 0x36, ATM128_DDRB = 0x37, ATM128_PORTB = 0x38,
  ATM128_PINC = 0x33, ATM128_DDRC = 0x34, ATM128_PORTC = 0x35,
  ATM128_PIND = 0x30, ATM128_DDRD = 0x31, ATM128_PORTD = 0x32,
  ATM128_PINE = 0x21, ATM128_DDRE = 0x22, ATM128_PORTE = 0x23,
};

/* A register by data-space address. With a constant address and bit,
 * avr-gcc turns `ATM128_REG(a) |= 1 << b` into a single sbi/cbi. */
#define ATM128_REG(addr) (*(volatile uint8_t*)(uint16_t)(addr))

/* Timer0's asynchronous-update busy flags: a write to TCNT0, OCR0 or TCCR0
 * reaches the 32 kHz domain only later, and a second write (or sleeping)
 * before that corrupts it. */
#define ATM128_T0_BUSY (_BV(TCN0UB) | _BV(OCR0UB) | _BV(TCR0UB))

static inline void atm128_wait_timer0_async(void) {
  while (ASSR & ATM128_T0_BUSY)
    ;
}

/* An interrupt handler in a nesC module, under avr-libc 2.0's vector names
 * (ATM128_ISR(TIMER0_COMP_vect) { ... }). It runs with interrupts off from
 * start to end, and nesC knows it (@atomic_hwevent). */
#define ATM128_ISR(vector) \
  void vector(void) __attribute__((signal, used, externally_visible)) @atomic_hwevent() @C()

/* nesC atomic sections: save SREG (with its I bit), disable interrupts, and
 * put SREG back at the end, so atomic sections nest. The empty asm with a
 * memory clobber stops the compiler from moving memory accesses across. */
typedef uint8_t __nesc_atomic_t;

inline __nesc_atomic_t __nesc_atomic_start(void) @spontaneous() {
  __nesc_atomic_t saved = SREG;
  cli();
  asm volatile("" : : : "memory");
  return saved;
}

inline void __nesc_atomic_end(__nesc_atomic_t saved) @spontaneous() {
  asm volatile("" : : : "memory");
  SREG = saved;
}

inline void __nesc_enable_interrupt(void) {
  sei();
}

inline void __nesc_disable_interrupt(void) {
  cli();
}

#endif
