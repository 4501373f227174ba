"""Where things are in the tree, for tools run from anywhere."""

import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOLCHAIN_BIN = os.path.join(ROOT, ".toolchain", "bin")
BUILD = os.path.join(ROOT, "build")


def use_tossim():
    """Puts the simulator's Python API (TOSSIM.py) on the import path."""
    path = os.path.join(ROOT, "tossim", "python")
    if path not in sys.path:
        sys.path.insert(0, path)
