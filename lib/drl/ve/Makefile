# The variable-elimination planner as a build tool (see ve_plan.h).
#   make       build/ve-gen
# Tools are written under a temporary name and renamed into place: builds
# run in parallel (test workers, sweeps), and one may execute a tool while
# another writes it ("Text file busy").
CC ?= gcc
CFLAGS ?= -O2 -Wall -Wextra -std=c99

all: build/ve-gen

build/ve-gen: gen/ve-gen.c ve_plan.c ve_plan.h VariableElimination.h ../FixedPoint.h Makefile
	@mkdir -p build
	$(CC) $(CFLAGS) -I. -I.. -o $@.$$$$.tmp gen/ve-gen.c ve_plan.c && mv -f $@.$$$$.tmp $@

clean:
	rm -rf build

.PHONY: all clean
