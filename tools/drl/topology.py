"""Radio topologies written in the TOSSIM file format (`gain SRC DST DBM`)."""

import math


def grid_links(motes, radius=1, gain_dbm=-60.0):
    """Motes on a square grid, row by row; each hears the motes within
    Chebyshev distance `radius` (radius 1: the 8 around it)."""
    cols = max(1, math.ceil(math.sqrt(motes)))
    links = []
    for s in range(motes):
        sr, sc = divmod(s, cols)
        for d in range(motes):
            dr, dc = divmod(d, cols)
            if s != d and max(abs(sr - dr), abs(sc - dc)) <= radius:
                links.append((s, d, gain_dbm))
    return links


def write(path, links, loss=None):
    with open(path, "w") as f:
        for s, d, g in links:
            f.write("gain %d %d %.1f\n" % (s, d, g))
            if loss:
                f.write("loss %d %d %g\n" % (s, d, loss))
