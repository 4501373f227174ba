COMPONENT=TestSchedulerAppC
include ../../../support/make/Makerules
