"""Host-side pieces of the TinyOS 2 serial protocol and mig message classes."""
