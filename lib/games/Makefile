# Matrix games for the learners (see game.h).
#   make       build/game-gen
# Tools are written under a temporary name and renamed into place: builds
# run in parallel (test workers, sweeps), and one may execute a tool while
# another writes it ("Text file busy").
CC ?= gcc
CFLAGS ?= -O2 -Wall -Wextra -std=gnu99

all: build/game-gen

build/game-gen: gen/game-gen.c game.c game.h Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -I. -o $@.$$$$.tmp gen/game-gen.c game.c && mv -f $@.$$$$.tmp $@

clean:
	rm -rf build

.PHONY: all clean
