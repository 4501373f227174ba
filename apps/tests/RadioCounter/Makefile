COMPONENT=RadioCounterAppC
# Its handler table is measured with two motes, so that each hears the other.
MICA2_HANDLER_MOTES = 2
include ../../../support/make/Makerules
