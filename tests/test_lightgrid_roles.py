"""An image on the wrong node, or a mote without its room, says so on its
serial port instead of hanging silently (LightGrid.h's lightgrid_error)."""

import os
import re
import tempfile

import pytest

from drl import chip, testbed

NOT_A_MOTE, NOT_ROOM_NODE, FOREIGN_ROOM, NO_ROOM = 1, 2, 3, 4


@pytest.fixture(scope="module")
def images():
    room2, mote2 = testbed.build_mica2("il", 2, 100)
    room1, _ = testbed.build_mica2("il", 1, 100)
    return room2, mote2, room1


def tag_of(image):
    gen = os.path.join(os.path.dirname(os.path.dirname(image)), "gen", "LightGridSetting.h")
    return int(re.search(r"#define LG_SETTING_TAG (0x[0-9a-f]+)", open(gen).read()).group(1), 16)


def errors_on(specs, seconds):
    """{node: [(code, node, tag, heard)]} from every node's serial port."""
    with tempfile.TemporaryDirectory() as tmp:
        chip.run(specs, seconds, serial_dir=tmp)
        out = {}
        for spec in specs:
            node = int(spec.split("=")[0])
            with open(os.path.join(tmp, "mote-%d.bin" % node), "rb") as f:
                found = testbed.mote_reports(f.read())["errors"]
            out[node] = [(e["code"], e["node"], e["tag"], e["heard"]) for e in found]
    return out


def test_images_on_the_wrong_nodes_report_it(images):
    room2, mote2, _ = images
    tag = tag_of(mote2)
    # The motes' image on node 0 and node 1, the room node's on node 2:
    # nobody beacons.
    found = errors_on(["0=%s" % mote2, "1=%s" % mote2, "2=%s" % room2], 6.5)
    assert found[0] == [(NOT_A_MOTE, 0, tag, 0)]
    assert found[2] == [(NOT_ROOM_NODE, 2, tag, 0)]
    assert found[1] == [(NO_ROOM, 1, tag, 0)]          # 5 s after its radio started


def test_a_mote_hears_a_room_of_another_setting(images):
    room2, mote2, room1 = images
    found = errors_on(["0=%s" % room1, "1=%s" % mote2], 3.0)
    assert tag_of(room1) != tag_of(mote2)
    assert found[0] == []
    assert found[1] and set(found[1]) == {(FOREIGN_ROOM, 1, tag_of(mote2), tag_of(room1))}
