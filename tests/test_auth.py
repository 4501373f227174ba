"""Authenticated neighbour and room messages (tos/lib/auth, issue 12): the
MAC is Chaskey-12 as published, on the PC and on the ATmega128; the layer
leaves learning untouched; a rebooted sender is still believed (its epoch
lives in EEPROM); a mote with another key is refused, by the room and by
its neighbours."""

import os

import pytest
from conftest import ROOT, run
from mica2_helpers import build_harness, build_mica2, run_firmware

from drl import chip, experiment, simrun, testbed

AUTH_LIB = os.path.join(ROOT, "lib", "auth")
# Chaskey-12's published test vectors: key 00 11 22 .. ff, message 00 01 ..
# (n - 1), the tag's first 8 bytes.
VECTORS = {0: "dd3e1849d6824555", 1: "ed1da89ec93179ca", 2: "98fe20a343cd666f", 3: "f6f418acdd7d9fa1"}
DRIVER = r"""
#include <stdio.h>
#include "chaskey.h"
%(io)s
int main(void) {
  uint8_t k[16], m[64], tag[8];
  auth_chaskey_key_t key;
  for (int i = 0; i < 16; i++) k[i] = (uint8_t)(0x11 * i);
  for (int i = 0; i < 64; i++) m[i] = (uint8_t)i;
  auth_chaskey_init(&key, k);
  for (int n = 0; n < 4; n++) {
    auth_chaskey(&key, m, n, tag, 8);
    for (int i = 0; i < 8; i++) put(tag[i]);
  }
  /* a message in two pieces, as the radio layer tags one */
  auth_chaskey_tag(&key, m, m + 16, 24, tag, 8);
  for (int i = 0; i < 8; i++) put(tag[i]);
  auth_chaskey(&key, m, 40, tag, 8);
  for (int i = 0; i < 8; i++) put(tag[i]);
  done();
  return 0;
}
"""
HOST_IO = "static void put(uint8_t b) { printf(\"%02x\", b); }\nstatic void done(void) { printf(\"\\n\"); }"
AVR_IO = """#include <avr/io.h>
#include <avr/interrupt.h>
#include <avr/sleep.h>
static void put(uint8_t b) { UCSR0B |= 1 << TXEN0; while (!(UCSR0A & (1 << UDRE0))) ; UDR0 = b; }
static void done(void) { cli(); sleep_enable(); sleep_cpu(); }
"""


def check_tags(hexes):
    for n, want in VECTORS.items():
        assert hexes[16 * n:16 * n + 16] == want, n
    split, whole = hexes[64:80], hexes[80:96]
    assert split == whole


def test_chaskey12_matches_its_published_vectors_on_the_pc_and_on_the_atmega128(tmp_path):
    src = tmp_path / "kat.c"
    src.write_text(DRIVER % {"io": HOST_IO})
    exe = tmp_path / "kat"
    assert run(["gcc", "-std=c99", "-Wall", "-Werror", "-I", AUTH_LIB, str(src),
                os.path.join(AUTH_LIB, "chaskey.c"), "-o", str(exe)]).returncode == 0
    check_tags(run([str(exe)]).stdout.strip())

    src.write_text(DRIVER % {"io": AVR_IO})
    elf = tmp_path / "kat.elf"
    done = run(["avr-gcc", "-mmcu=atmega128", "-Os", "-std=gnu99", "-I", AUTH_LIB, str(src),
                os.path.join(AUTH_LIB, "chaskey.c"), "-o", str(elf)])
    assert done.returncode == 0, done.stderr
    build_harness()
    check_tags(bytes(b for _, b in run_firmware(str(elf), 7372800).uart).hex())


# The simulator's build remembers its last tags (a frame's receivers ask
# for the tag its sender computed): a stream of tags under two keys, with
# repeats near and far (past the memo's 8 entries), split or whole heads,
# every tag length, must come out as the plain computation's.
MEMO_DRIVER = r"""
#include <stdio.h>
#include "chaskey.h"
int main(void) {
  uint8_t k[2][16], m[64][60], tag[16];
  auth_chaskey_key_t key[2];
  uint32_t x = 12345;
  for (int i = 0; i < 16; i++) { k[0][i] = (uint8_t)i; k[1][i] = (uint8_t)(i == 15); }
  auth_chaskey_init(&key[0], k[0]);
  auth_chaskey_init(&key[1], k[1]);
  for (int i = 0; i < 64; i++)
    for (int j = 0; j < 60; j++) { x = x * 1103515245u + 12345u; m[i][j] = (uint8_t)(x >> 16); }
  for (int n = 0; n < 4000; n++) {
    x = x * 1103515245u + 12345u;
    int msg = (int)((x >> 8) % ((x >> 20) % 2 ? 4u : 40u)), which = (int)((x >> 4) & 1);
    int rest = (msg + (int)((x >> 24) & 1)) % 64;   /* one head, two rests */
    int restlen = msg % 3 == 0 ? 0 : 20 + msg % 25 - (int)((x >> 28) & 1) * 3;   /* or shorter */
    int taglen = 1 + (int)((x >> 12) % 16);
    auth_chaskey_tag(&key[which], m[msg], m[rest] + 16, (uint8_t)restlen, tag, (uint8_t)taglen);
    for (int i = 0; i < taglen; i++) printf("%02x", tag[i]);
    printf("\n");
  }
  return 0;
}
"""


def test_the_simulators_remembered_tags_are_the_computed_ones(tmp_path):
    src = tmp_path / "memo.c"
    src.write_text(MEMO_DRIVER)
    outputs = []
    for flags in ([], ["-DTOSSIM"]):
        exe = tmp_path / ("memo%d" % len(outputs))
        done = run(["gcc", "-std=c99", "-O2", "-Wall", "-Werror", "-I", AUTH_LIB] + flags +
                   [str(src), os.path.join(AUTH_LIB, "chaskey.c"), "-o", str(exe)])
        assert done.returncode == 0, done.stderr
        outputs.append(run([str(exe)]).stdout.split())
    plain, remembered = outputs
    assert len(plain) == 4000 and len(set(plain)) > 100
    assert remembered == plain


def lightgrid(learner, auth, iterations=3000):
    d = experiment.build(learner, "2", auth=auth)
    return simrun.batch(d, setting=experiment.setting_file("2"), iterations=iterations, seed=1, channel="ideal",
                        boot_spread=0.05, window=1000, per_mote=True)


@pytest.mark.parametrize("learner", ["dvf", "cql"])
def test_authentication_leaves_learning_as_it_was_and_refuses_nothing_genuine(learner):
    on, off = lightgrid(learner, True), lightgrid(learner, False)
    for key in ("greedy_optimal_fraction", "performed_optimal_fraction", "converged_at", "final_greedy",
                "mean_global_reward", "missing_acts"):
        assert on["room"][key] == off["room"][key], key
    for key in ("tx_packets", "rx_packets"):
        assert on[key] == off[key], key
    motes = simrun.per_mote(on)
    for m in range(1, 6):       # every frame 8 bytes longer: the counter and the tag
        assert int(motes[m]["tx_bytes"]) == int(simrun.per_mote(off)[m]["tx_bytes"]) + 8 * int(motes[m]["tx"])


def radio_counter_received(serial_dir, mote):
    from drl import cli, dump, messages
    cls = messages.load(*cli.REPORT)
    with open(os.path.join(serial_dir, "mote-%d.bin" % mote), "rb") as f:
        records, _ = dump.decode_stream(f.read(), cls)
    return records[-1]["received"]


def test_on_the_chip_a_rebooted_sender_is_believed_because_its_epoch_outlives_the_reset(tmp_path):
    # RadioCounter over the authenticated radio, two motes. Mote 0's MCU is
    # reset at 5 s: its sequence numbers start again, but under the next
    # epoch, which it read from its EEPROM and wrote back plus one, so mote 1
    # takes its frames as before. (With the epoch lost, every frame after the
    # reset would carry a counter below the last one and be refused.)
    flags = "-DAM_AUTH -I%s -I%s" % (os.path.join(ROOT, "tos", "lib", "auth"), AUTH_LIB)
    elf = build_mica2("tests/RadioCounter", "build/auth", flags).elf
    got = {}
    for case, reboot in (("steady", None), ("reset", [(0, 5.0)])):
        serial = tmp_path / case
        serial.mkdir()
        report = chip.run(["0-1=%s" % elf], 20.0, serial_dir=str(serial), reboot=reboot)
        assert report["exit_status"] == 0
        got[case] = radio_counter_received(str(serial), 1)
    assert got["steady"] > 30, got
    assert got["reset"] >= got["steady"] - 3, got   # the frames of the reset's moment, at most


def test_on_the_chip_a_mote_with_another_key_is_refused_and_the_others_carry_on():
    room, mote = testbed.build_mica2("il", 2, 40)
    _, stranger = testbed.build_mica2("il", 2, 40, key="00112233445566778899aabbccddeeff")
    assert stranger != mote
    seconds = 1.0 + testbed.period_ms("il", 2, image=mote) / 1024.0 * 44
    out = {}
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        report = chip.run(["0=%s" % room, "1-4=%s" % mote, "5=%s" % stranger], seconds, serial_dir=tmp)
        out = testbed._collect(tmp, 5)
    assert report["exit_status"] == 0
    room_status = out["room"]["status"]
    assert room_status["auth_replayed"] == 0
    for m in range(1, 5):
        final = out["motes"][m]["final"]
        assert final["iteration"] >= 39 and final["lost"] <= 2
        assert final["auth_replayed"] == 0 and final["auth_forged"] == 0
    # Mote 5 refuses every beacon (their tags are under another key), so it
    # never acts: the room counts it missing in every iteration, and it says
    # that it hears no room.
    assert out["room"]["motes"][5]["acts"] == 0
    assert out["room"]["motes"][5]["missing"] >= 39
    assert out["room"]["motes"][1]["missing"] == 0
    assert any(e["code"] == 4 for e in out["motes"][5]["errors"])      # LIGHTGRID_NO_ROOM
