import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
for sub in ("tools", os.path.join("tossim", "python")):
    path = os.path.join(ROOT, sub)
    if path not in sys.path:
        sys.path.insert(0, path)

from drl import simrun  # noqa: E402  (needs the path above)

# The suite's simulator builds skip link-time optimisation: a hundred builds
# of short runs would spend more on it than it saves, and it changes no
# output (test_sim_reference checks that against the default).
os.environ.setdefault("SIM_LTO", "")

_built = {}


def build_sim(app):
    """Builds apps/<app> for the simulator once per test session; returns its build/sim."""
    if app not in _built:
        _built[app] = simrun.build(app)
    return _built[app]


@pytest.fixture(scope="session")
def sim_app():
    return build_sim


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def compile_host_c99(tmp_path, source, include_dir):
    """Compiles a probe as strict C99 on the host (-pedantic, -Wconversion, -Werror);
    returns the compiler's result."""
    src = tmp_path / "probe.c"
    src.write_text(source)
    return run(["gcc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Wconversion", "-Werror",
                "-I", include_dir, "-c", str(src), "-o", str(tmp_path / "probe.o")])


def one_error_line(done, *words):
    """A refused command: non-zero exit and one stderr line holding every word; the line."""
    assert done.returncode != 0
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, done.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def radio_counter_simapp(sim_app):
    return os.path.join(sim_app("tests/RadioCounter"), "simapp")


def pytest_collection_modifyitems(items):
    """Files that hold a long run (a `slow` test) go first, each file's tests
    in their order: `make test` hands files to its workers in this order
    (--no-loadscope-reorder), so the longest start at once and no worker
    is left finishing one alone while the other idles."""
    slow_files = {item.path for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.path not in slow_files)
