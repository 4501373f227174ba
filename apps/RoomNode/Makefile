# The room node of the light grid: node 0, on the MIB510 next to the PC.
#   make mica2 DRL=dvf SETTING=2 ENVIRONMENT=partial RHO=0.2 SEED=1 ITERATIONS=60000
#   make mica2 DRL=dvf SETTING=2 install,0 mib510,/dev/ttyUSB0
# SETTING and ENVIRONMENT (deterministic, partial, full; RHO for the last two)
# are the experiment's; SEED seeds the room's draws of T(rho); ITERATIONS is
# how long the experiment runs. DRL is the learner the motes run: the room
# paces iterations with the period that learner needs over the radio.
COMPONENT=RoomNodeAppC
LIGHTGRID_ROLE := room
LIGHTGRID_BUILD_TAG = -$(ROOM_TAG)
override CFLAGS += -DLIGHTGRID_RADIO_ROOM $(ROOM_DEFINES)

ifneq ($(filter sim,$(MAKECMDGOALS)),)
$(error the room node runs in the simulator inside the motes' image: make sim ROOM=node in apps/LightGrid)
endif

include ../LightGrid/LightGrid.mk
