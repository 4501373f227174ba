COMPONENT=TestActivityTimeAppC
include ../../../support/make/Makerules
