"""TinyOS 2.1.2 habits the OS core keeps (issue 13, item 2).

- The serial AM layer's send writes only the destination, type and length:
  a frame's source and group reach the PC as the message held them (the
  bytes a mote puts on its serial port, in the simulator and on the chip).
- ActiveMessageAddress has 2.1.2's signature: amAddress(), amGroup(),
  setAddress(group, addr) and the changed() event.
- The tools say which mote a report came from by the capture it was read
  from (mote-ID.bin) or the report's own fields, never by the frame's source.
"""

import json
import os
import subprocess

import pytest

import mica2_helpers as m2
from drl import dump, messages
from tinyos import serial

ROOT = m2.ROOT
LIGHTGRID = os.path.join(ROOT, "scripts", "lightgrid")
REPORT_HEADER = os.path.join(ROOT, "apps", "tests", "RadioCounter", "RadioCounter.h")

# A mote that sets its own address and group through ActiveMessageAddress,
# then sends two serial AM frames of type 6 holding (amAddress, amGroup, how
# many changed events came): the first after writing a source and a group
# into the message through the serial AMPacket, the second from a buffer
# nobody wrote a header into.
PROBE_APP = {
    "Makefile": "COMPONENT=ProbeAppC\ninclude %s/support/make/Makerules\n" % ROOT,
    "ProbeAppC.nc": """
configuration ProbeAppC { }
implementation {
  components MainC, ProbeC, SerialActiveMessageC, new SerialAMSenderC(6), ActiveMessageAddressC;
  ProbeC.Boot -> MainC;
  ProbeC.SerialControl -> SerialActiveMessageC;
  ProbeC.AMSend -> SerialAMSenderC;
  ProbeC.AMPacket -> SerialAMSenderC;
  ProbeC.ActiveMessageAddress -> ActiveMessageAddressC;
}
""",
    "ProbeC.nc": """
module ProbeC {
  uses interface Boot;
  uses interface SplitControl as SerialControl;
  uses interface AMSend;
  uses interface AMPacket;
  uses interface ActiveMessageAddress;
}
implementation {
  message_t stamped;
  message_t plain;
  uint8_t changes;

  void fill(message_t* m) {
    uint8_t* p = call AMSend.getPayload(m, 4);
    am_addr_t a = call ActiveMessageAddress.amAddress();
    p[0] = a >> 8;
    p[1] = a & 0xFF;
    p[2] = call ActiveMessageAddress.amGroup();
    atomic p[3] = changes;
  }

  event void Boot.booted() {
    call ActiveMessageAddress.setAddress(0x5A, 0x0102);
    call SerialControl.start();
  }

  event void SerialControl.startDone(error_t err) {
    fill(&stamped);
    call AMPacket.setSource(&stamped, 0x0B0C);
    call AMPacket.setGroup(&stamped, 0x77);
    call AMSend.send(0x0042, &stamped, 4);
  }

  event void SerialControl.stopDone(error_t err) { }

  event void AMSend.sendDone(message_t* m, error_t err) {
    if (m == &stamped) {
      fill(&plain);
      call AMSend.send(AM_BROADCAST_ADDR, &plain, 4);
    }
  }

  async event void ActiveMessageAddress.changed() { atomic changes++; }
}
""",
}

PAYLOAD = bytes([0x01, 0x02, 0x5A, 0x01])     # address 0x0102, group 0x5A, one change
EXPECTED = [
    {"dest": 0x0042, "src": 0x0B0C, "group": 0x77, "type": 6, "length": 4, "payload": PAYLOAD},
    {"dest": 0xFFFF, "src": 0x0000, "group": 0x00, "type": 6, "length": 4, "payload": PAYLOAD},
]


def probe_app(tmp_path, replace=None):
    app = tmp_path / "Probe"
    app.mkdir()
    for name, text in PROBE_APP.items():
        for old, new in (replace or {}).items():
            text = text.replace(old, new)
        (app / name).write_text(text)
    return app


def frames_of(data):
    frames, stats = serial.decode_frames(data)
    assert stats.bad_crc == stats.bad_escape == stats.too_short == stats.unknown_protocol == 0
    out = []
    for f in frames:
        am = serial.parse_am(f)
        out.append({"dest": am.dest, "src": am.src, "group": am.group, "type": am.type,
                    "length": am.length, "payload": am.payload})
    return out


def test_serial_send_leaves_source_and_group_in_the_simulator(tmp_path):
    app = probe_app(tmp_path)
    done = m2.run_make(["sim"], cwd=str(app))
    assert done.returncode == 0, done.stderr
    out = tmp_path / "serial"
    out.mkdir()
    run = m2.run([str(app / "build" / "sim" / "simapp"), "--motes", "2", "--seconds", "2",
                  "--serial-dir", str(out)])
    assert run.returncode == 0, run.stderr
    for mote in (0, 1):
        # Both motes set the same address and group: the captures are told
        # apart by their files, not by anything in the frames.
        assert frames_of((out / ("mote-%d.bin" % mote)).read_bytes()) == EXPECTED


def test_serial_send_leaves_source_and_group_on_the_chip(tmp_path):
    m2.build_harness()
    app = probe_app(tmp_path)
    done = m2.run_make(["mica2"], cwd=str(app))
    assert done.returncode == 0, done.stderr
    result = m2.run_firmware(str(app / "build" / "mica2" / "main.exe"), 3000000)
    got = [msg for _, msg in m2.decode_stream(result.uart)]
    assert got == EXPECTED


@pytest.mark.parametrize("target", ["sim", "mica2"])
def test_the_old_address_commands_are_gone(tmp_path, target):
    """setAmGroup/setAmAddress were this tree's own; 2.1.2's interface has
    setAddress(group, addr) only, so a caller of the old one does not build."""
    app = probe_app(tmp_path, {"call ActiveMessageAddress.setAddress(0x5A, 0x0102);":
                               "call ActiveMessageAddress.setAmGroup(0x5A);"})
    done = m2.run_make([target], cwd=str(app))
    assert done.returncode != 0
    assert "setAmGroup" in done.stderr


def test_the_tools_attribute_reports_by_capture_and_payload(sim_app, tmp_path):
    """RadioCounter leaves its reports' source as found (zero); each mote's
    capture, and the report's own node field, say whose report it is."""
    sim_dir = sim_app("tests/RadioCounter")
    out = tmp_path / "serial"
    out.mkdir()
    done = m2.run([os.path.join(sim_dir, "simapp"), "--motes", "3", "--seconds", "25",
                   "--serial-dir", str(out)])
    assert done.returncode == 0, done.stderr
    cls = messages.load(REPORT_HEADER, "radio_count_report", [os.path.dirname(REPORT_HEADER)])
    for mote in range(3):
        records, stats = dump.decode_stream((out / ("mote-%d.bin" % mote)).read_bytes(), cls)
        assert dump.corrupt_count(stats) == 0
        assert len(records) == 2
        assert all(r["node"] == mote and r["src"] == 0 for r in records), records
    # lightgrid radio-counter reads the same captures: each mote's last report is its own.
    done = subprocess.run([LIGHTGRID, "radio-counter", "--motes", "3", "--seconds", "25", "--json", "--no-energy"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert [m["report"]["node"] for m in summary["per_mote"]] == [0, 1, 2]
