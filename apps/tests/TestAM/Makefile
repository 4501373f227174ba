COMPONENT=TestAMAppC
include ../../../support/make/Makerules
