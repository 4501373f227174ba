# The variable-elimination planner as a build tool (see ve_plan.h).
#   make       build/ve-gen
CC ?= gcc
CFLAGS ?= -O2 -Wall -Wextra -std=c99

all: build/ve-gen

build/ve-gen: gen/ve-gen.c ve_plan.c ve_plan.h VariableElimination.h ../FixedPoint.h Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -I. -I.. -o $@ gen/ve-gen.c ve_plan.c

clean:
	rm -rf build

.PHONY: all clean
