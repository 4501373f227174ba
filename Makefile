# Top-level targets. Applications also build on their own, TinyOS style:
#   cd apps/Blink && make mica2 install,1 mib510,/dev/ttyUSB0
#
#   make deps    install the toolchain and Python packages (as root, idempotent)
#   make sim     build every simulator application
#   make mica2   build every Mica2 firmware and the simavr harness
#   make test    run the test suite (TEST_JOBS=N workers; one per core by default)
#   make test-quick  the suite less its long statistical and chip runs (-m 'not slow')
#   make bench   simulator speed figures (light-grid runs, events per second)
#   make results the thesis's protocol and docs/results.md (hours for what is not in docs/results/*/runs.parquet; RUNS=200 for a sample)
#   make clean   remove build outputs

KNOWN_GOALS := all deps sim mica2 test test-quick bench results clean help
UNKNOWN_GOALS := $(filter-out $(KNOWN_GOALS),$(MAKECMDGOALS))
ifneq ($(UNKNOWN_GOALS),)
$(error unknown target '$(firstword $(UNKNOWN_GOALS))' (targets: $(KNOWN_GOALS)))
endif

PYTHON := .venv/bin/python
SIM_APPS := apps/LightGrid apps/tests/TestLearnerReplay apps/tests/RadioCounter apps/tests/SerialEcho apps/tests/TestAM apps/tests/TestEnergy \
            apps/tests/TestScheduler apps/tests/TestTimers apps/tests/SerialCounter apps/tests/TestRadioControl
MICA2_APPS := apps/Blink apps/tests/TestLearnerReplay apps/tests/RadioCounter apps/tests/SerialCounter apps/tests/SerialEcho apps/tests/TestAM \
              apps/tests/TestActivityTime apps/tests/TestEnergy apps/tests/TestRadioControl apps/tests/TestScheduler \
              apps/tests/TestTimers
# Every learner that fits a Mica2 (all but the centralized one), on Setting 2.
MICA2_LEARNERS := $(patsubst lib/drl/%/LearnerConfig.h,%,$(shell grep -l '^\#define DRL_MICA2 1' lib/drl/*/LearnerConfig.h))
HARNESS := platforms/mica2/simavr

.PHONY: all deps sim mica2 test test-quick bench results clean help
all: sim mica2

help:
	@sed -n 's/^#   \(make .*\)/\1/p' Makefile

deps:
	scripts/bootstrap

sim:
	@for app in $(SIM_APPS); do $(MAKE) -s -C $$app sim || exit 1; done

mica2:
	@for app in $(MICA2_APPS); do $(MAKE) -s -C $$app mica2 || exit 1; done
	@for drl in $(MICA2_LEARNERS); do $(MAKE) -s -C apps/LightGrid mica2 DRL=$$drl || exit 1; done
	@$(MAKE) -s -C apps/RoomNode mica2
	@$(MAKE) -s -C $(HARNESS)

# Test files spread over one worker per core (pytest-xdist); a file's tests
# stay on one worker, so its module fixtures run once. TEST_JOBS=0: no workers.
TEST_JOBS ?= $(shell nproc)
PYTEST := $(PYTHON) -m pytest tests -q -n $(TEST_JOBS) --dist loadfile --no-loadscope-reorder

test:
	$(PYTEST)

test-quick:
	$(PYTEST) -m 'not slow'

bench:
	scripts/lightgrid bench

results:
	scripts/lightgrid results $(if $(RUNS),--runs $(RUNS)) $(if $(SIDE_RUNS),--side-runs $(SIDE_RUNS))

clean:
	@for app in $(SIM_APPS) $(MICA2_APPS) apps/RoomNode; do rm -rf $$app/build; done
	rm -rf lib/lightgrid/build
	@$(MAKE) -s -C $(HARNESS) clean
	rm -rf build
