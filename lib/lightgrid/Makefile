# The light-grid room model (see README.md).
#   make            build/liblightgrid.so (for ctypes) and build/lightgrid-gen
#   make avr-check  compile the three library sources with avr-gcc (Mica2)
#   make clean
# Tools are written under a temporary name and renamed into place: builds
# run in parallel (test workers, sweeps), and one may execute a tool while
# another writes it ("Text file busy").
CC ?= gcc
AVR_CC ?= avr-gcc
CFLAGS ?= -O2 -Wall -Wextra -std=c99
AVR_CFLAGS ?= -Os -Wall -Wextra -std=c99 -mmcu=atmega128

SRCS := lg_setting.c lg_room.c lg_env.c
HDRS := lightgrid.h

all: build/liblightgrid.so build/lightgrid-gen

build/liblightgrid.so: $(SRCS) $(HDRS) Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -fPIC -shared -o $@.$$$$.tmp $(SRCS) && mv -f $@.$$$$.tmp $@

build/lightgrid-gen: gen/lightgrid-gen.c $(SRCS) $(HDRS) Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -o $@.$$$$.tmp gen/lightgrid-gen.c $(SRCS) && mv -f $@.$$$$.tmp $@

avr-check: $(SRCS) $(HDRS)
	@mkdir -p build/avr
	@for src in $(SRCS); do \
	  $(AVR_CC) $(AVR_CFLAGS) -c -o build/avr/$${src%.c}.o $$src || exit 1; \
	done

clean:
	rm -rf build

.PHONY: all avr-check clean
