# Bare-C Mica2 firmware for the mica2-net tests (tests/test_chip_net.py):
# one source, a build per role (see cc1000_test.c).
#   make              build/cc1000_{tx,rx,crash,stack,isrstack,overrun,noinit,jam}.elf,
#                     badmodem (rx with a MODEM0 setting mica2-net does not
#                     model) and mixed (tx of good, bad-CRC and over-long
#                     frames)
#   make clean
CC = avr-gcc
CFLAGS = -mmcu=atmega128 -Os -std=gnu99 -Wall -Wextra -DF_CPU=7372800UL
ROLES = tx rx crash stack isrstack overrun noinit jam

all: $(ROLES:%=build/cc1000_%.elf) build/cc1000_badmodem.elf build/cc1000_mixed.elf

build/cc1000_mixed.elf: cc1000_test.c Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -DROLE_TX -DTX_MIXED -o $@ $<

build/cc1000_badmodem.elf: cc1000_test.c Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -DROLE_RX -DMODEM0_VALUE=0x45 -o $@ $<

build/cc1000_%.elf: cc1000_test.c Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -DROLE_$(shell echo $* | tr a-z A-Z) -o $@ $<

clean:
	rm -rf build

.PHONY: all clean
