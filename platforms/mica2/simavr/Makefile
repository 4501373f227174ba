# The simavr harnesses for Mica2 firmware, built against Debian's libsimavr:
#   build/mica2-run   one mote: UART0 and LEDs (mica2-run.c)
#   build/mica2-net   a network of motes with CC1000 radios on a bit-level
#                     channel (mica2-net.c, cc1000_model.c, channel.c)
#   make            both
#   make clean
CC ?= gcc
CFLAGS ?= -O2 -g -Wall -Wextra
LDLIBS = -lsimavr -lelf

all: build/mica2-run build/mica2-net

build/mica2-run: mica2-run.c mica2_mcu.h harness.h
	@mkdir -p build
	$(CC) $(CFLAGS) -o $@ $< $(LDLIBS)

NET_SOURCES = mica2-net.c cc1000_model.c channel.c
build/mica2-net: $(NET_SOURCES) cc1000_model.h channel.h mica2_mcu.h harness.h
	@mkdir -p build
	$(CC) $(CFLAGS) -o $@ $(NET_SOURCES) $(LDLIBS) -lm

clean:
	rm -rf build

.PHONY: all clean
