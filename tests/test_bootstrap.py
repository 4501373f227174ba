"""scripts/bootstrap is idempotent: run again, it changes nothing."""

import os

import pytest
from conftest import ROOT, run


def snapshot():
    state = {}
    for top in (".toolchain", ".venv"):
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for f in files:
                p = os.path.join(dirpath, f)
                if "__pycache__" not in p:
                    st = os.lstat(p)
                    state[p] = (st.st_size, st.st_mtime_ns)
    return state


@pytest.mark.skipif(os.geteuid() != 0, reason="bootstrap installs Debian packages: root only")
def test_second_run_changes_nothing():
    before = snapshot()
    done = run([os.path.join(ROOT, "scripts", "bootstrap")])
    assert done.returncode == 0, done.stderr
    assert "Debian packages present" in done.stdout
    assert "nescc with i386 nesc1 present" in done.stdout
    assert "Python packages present" in done.stdout
    assert snapshot() == before


def test_the_nesc1_in_use_is_the_32_bit_build():
    with open(os.path.join(ROOT, ".toolchain", "lib", "ncc", "nesc1"), "rb") as f:
        elf = f.read(5)
    assert elf[:4] == b"\x7fELF" and elf[4] == 1        # ELFCLASS32
    done = run([os.path.join(ROOT, ".toolchain", "bin", "nescc"), "--version"])
    assert done.returncode == 0 and "nescc: 1.3.5" in done.stdout
