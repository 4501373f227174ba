COMPONENT=BlinkAppC
include ../../support/make/Makerules
