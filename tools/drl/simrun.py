"""Building simulator applications and running the batch runner."""

import os
import subprocess

from . import paths


class RunError(RuntimeError):
    pass


def app_dir(app):
    apps = os.path.join(paths.ROOT, "apps")
    d = os.path.join(apps, app)
    if not os.path.isfile(os.path.join(d, "Makefile")):
        known = sorted(os.path.relpath(r, apps) for r, _, files in os.walk(apps) if "Makefile" in files)
        raise RunError("no application '%s' (known: %s)" % (app, ", ".join(known)))
    return d


def build(app):
    """`make sim` for apps/<app>; returns its build/sim directory."""
    d = app_dir(app)
    done = subprocess.run(["make", "-s", "sim"], cwd=d, capture_output=True, text=True)
    if done.returncode != 0:
        raise RunError("make sim in %s failed:\n%s" % (d, done.stderr.strip()))
    return os.path.join(d, "build", "sim")


def batch(sim_dir, **options):
    """Runs simapp with --key value options; returns its `name: value` results."""
    cmd = [os.path.join(sim_dir, "simapp")]
    for key, value in options.items():
        if value is None or value is False:
            continue
        cmd.append("--" + key.replace("_", "-"))
        if value is not True:
            cmd.append(str(value))
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RunError(done.stderr.strip() or "simapp exited with %d" % done.returncode)
    results, motes = {}, []
    for line in done.stdout.splitlines():
        key, _, value = line.partition(": ")
        if key.startswith("mote "):
            motes.append(line)
        else:
            results[key] = value
    results["per_mote"] = motes
    return results
