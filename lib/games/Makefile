# Matrix games for the learners (see game.h).
#   make       build/game-gen
CC ?= gcc
CFLAGS ?= -O2 -Wall -Wextra -std=gnu99

all: build/game-gen

build/game-gen: gen/game-gen.c game.c game.h Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -I. -o $@ gen/game-gen.c game.c

clean:
	rm -rf build

.PHONY: all clean
