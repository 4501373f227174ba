COMPONENT=TestEnergyAppC
include ../../../support/make/Makerules
