COMPONENT=SerialCounterAppC
include ../../../support/make/Makerules
