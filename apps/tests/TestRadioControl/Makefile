COMPONENT=TestRadioControlAppC
include ../../../support/make/Makerules
