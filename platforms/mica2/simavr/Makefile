# mica2-run, the simavr harness for Mica2 firmware (see mica2-run.c), built
# against Debian's libsimavr into build/mica2-run.
#   make            build/mica2-run
#   make clean
CC ?= gcc
CFLAGS ?= -O2 -g -Wall -Wextra
LDLIBS = -lsimavr -lelf

build/mica2-run: mica2-run.c
	@mkdir -p build
	$(CC) $(CFLAGS) -o $@ $< $(LDLIBS)

clean:
	rm -rf build

.PHONY: clean
