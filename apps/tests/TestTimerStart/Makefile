COMPONENT=TestTimerStartAppC
include ../../../support/make/Makerules
