# The light-grid application, with the learner and the setting chosen at build
# time:
#   make sim DRL=il SETTING=2          build/il-setting2/sim/simapp
#   make mica2 DRL=dvf SETTING=3       build/dvf-setting3/mica2/main.exe
# DRL names a directory of lib/drl/ (il, ...); SETTING is a number (a file of
# lib/lightgrid/settings/), the path of a setting file, or the path of a matrix
# game (lib/games/*.game, for testing the learners). The setting's constants
# are generated into the build directory by lightgrid-gen (game-gen for a game).
COMPONENT=LightGridAppC

LIGHTGRID_ROOT := $(abspath ../..)
DRL ?= il
SETTING ?= 2
DRL_DIR := $(LIGHTGRID_ROOT)/lib/drl/$(DRL)
ifeq ($(wildcard $(DRL_DIR)/LearnerC.nc),)
$(error DRL=$(DRL) is not a learner: known are $(notdir $(patsubst %/LearnerC.nc,%,$(wildcard $(LIGHTGRID_ROOT)/lib/drl/*/LearnerC.nc))))
endif
ifneq ($(shell echo '$(SETTING)' | grep -Ex '[0-9]+'),)
SETTING_FILE := $(LIGHTGRID_ROOT)/lib/lightgrid/settings/setting$(SETTING).conf
else
SETTING_FILE := $(abspath $(SETTING))
endif
ifeq ($(wildcard $(SETTING_FILE)),)
$(error SETTING=$(SETTING): there is no setting file $(SETTING_FILE))
endif

# A build directory per learner, setting and extra flags (DEFINES, e.g.
# DEFINES="-DDRL_GAMMA16=0"), so that builds of different cases live side by side.
DEFINES ?=
BUILD_TAG := $(if $(strip $(DEFINES)),-$(shell echo '$(strip $(DEFINES))' | md5sum | cut -c1-8))
# The Mica2 image needs the CC1000 radio stack and the room node's client
# (RoomC), neither written yet; the simulator runs every learner meanwhile.
ifneq ($(filter mica2,$(MAKECMDGOALS)),)
$(error LightGrid does not build for the Mica2 yet: its CC1000 radio stack and the room-node client (RoomC) are still to come; build it for the simulator with 'make sim DRL=$(DRL)')
endif

BUILDDIR := build/$(DRL)-$(basename $(notdir $(SETTING_FILE)))$(BUILD_TAG)
GEN_DIR := $(BUILDDIR)/gen
ifeq ($(suffix $(SETTING_FILE)),.game)
LIGHTGRID_GEN := $(LIGHTGRID_ROOT)/lib/games/build/game-gen
GEN_MAKE_DIR := $(LIGHTGRID_ROOT)/lib/games
else
LIGHTGRID_GEN := $(LIGHTGRID_ROOT)/lib/lightgrid/build/lightgrid-gen
GEN_MAKE_DIR := $(LIGHTGRID_ROOT)/lib/lightgrid
endif
# Six motes are all a light grid needs (node 0 is the room's); a small
# simulator build keeps each mote's variables close together.
SIM_MAX_MOTES ?= 16
VE_GEN := $(LIGHTGRID_ROOT)/lib/drl/ve/build/ve-gen
PREBUILD := $(GEN_DIR)/LightGridSetting.h $(GEN_DIR)/VePlan.h
# Room for the serial reports (lightgrid_traffic is 37 bytes) and the learners' messages
# (a VE table over three motes is 57).
override CFLAGS += $(DEFINES) -DTOSH_DATA_LENGTH=64 -I$(DRL_DIR) -I$(LIGHTGRID_ROOT)/lib/drl \
  -I$(LIGHTGRID_ROOT)/lib/drl/ve -I$(LIGHTGRID_ROOT)/lib/lightgrid -I$(GEN_DIR)

include ../../support/make/Makerules

.PHONY: $(LIGHTGRID_GEN)
$(LIGHTGRID_GEN):
	@$(MAKE) -s -C $(GEN_MAKE_DIR)

# Replaced only when its text changes, so an unchanged setting rebuilds nothing.
$(GEN_DIR)/LightGridSetting.h: $(SETTING_FILE) $(LIGHTGRID_GEN)
	@mkdir -p $(GEN_DIR)
	@$(LIGHTGRID_GEN) $(SETTING_FILE) -o $@.tmp
	@cmp -s $@.tmp $@ && rm $@.tmp || mv $@.tmp $@

.PHONY: $(VE_GEN)
$(VE_GEN):
	@$(MAKE) -s -C $(LIGHTGRID_ROOT)/lib/drl/ve

# The variable-elimination plan of the setting's coordination graph (for CQL).
$(GEN_DIR)/VePlan.h: $(GEN_DIR)/LightGridSetting.h $(VE_GEN)
	@masks=$$(sed -n 's/^#define LG_SETTING_NEIGHBOURS {\(.*\)}/\1/p' $< | tr -d ,); \
	  $(VE_GEN) DRL_VE $$masks -o $@.tmp
	@cmp -s $@.tmp $@ && rm $@.tmp || mv $@.tmp $@
