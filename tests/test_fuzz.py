"""The fuzz harnesses of tests/fuzz/ (scripts/fuzz): built, every seed
replayed, then each run for a short fixed number of inputs. A property that
fails or a sanitizer report fails the test, naming the input it saved."""

import os
import shutil
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
FUZZ = os.path.join(ROOT, "scripts", "fuzz")
RUNS = 1500      # per harness: the whole test stays within about 30 s on two cores


def have_libfuzzer():
    for cc in ("clang-14", "clang"):
        if shutil.which(cc):
            probe = subprocess.run([cc, "-fsanitize=fuzzer", "-x", "c", "-", "-o", os.devnull],
                                   input="int LLVMFuzzerTestOneInput(const char*d,unsigned long n){return 0;}",
                                   capture_output=True, text=True)
            return probe.returncode == 0
    return False


pytestmark = pytest.mark.skipif(not have_libfuzzer() and not os.environ.get("CI"),
                                reason="clang with libFuzzer not installed (scripts/bootstrap installs it)")


def fuzz(work, *args):
    done = subprocess.run([FUZZ, "--work", str(work), "--jobs", "2"] + list(args),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_harnesses_replay_their_seeds_and_survive_a_short_run(tmp_path):
    out = fuzz(tmp_path, "--replay")
    for name in ("setting", "topology", "ve", "serial_rx", "decoder"):
        assert "fuzz_%s_execs: " % name in out, out
    out = fuzz(tmp_path, "--runs", str(RUNS))
    for name in ("setting", "topology", "ve", "serial_rx", "decoder"):
        assert "fuzz_%s_execs: %d" % (name, RUNS) in out, out
