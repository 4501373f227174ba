COMPONENT=RadioCounterAppC
include ../../../support/make/Makerules
