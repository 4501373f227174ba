COMPONENT=SerialEchoAppC
include ../../../support/make/Makerules
