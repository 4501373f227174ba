"""The project's host tools: simulator runs, benchmarks, serial dumps."""
