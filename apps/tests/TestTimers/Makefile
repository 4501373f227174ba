COMPONENT=TestTimersAppC
include ../../../support/make/Makerules
