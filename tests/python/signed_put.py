"""A second controller's attempt to fly a rig, built from docs/protocol.md alone: protocol
v4 frames (version byte, CRC-32, postcard message, signature trailer) signed with HMAC-SHA256
by KEYFILE's key, put as a Zenoh client opened from CONFIG (a JSON5 file).

    python signed_put.py CONFIG KEYFILE RIG_ID OWNER ROUNDS

Each round puts an arm, a motor command of 14.35 Hz, a heartbeat and a disarm, 20 ms apart.
OWNER is `self` (the frames name KEYFILE's own key id: the rig must refuse them because
another key owns the flight) or a key id as the rig prints it (the frames name that owner
but carry KEYFILE's signature: the rig must drop them as forged). Prints one JSON line: the
key id of KEYFILE and the number of frames put.
"""
import hashlib
import hmac
import json
import struct
import sys
import time
import zlib

import zenoh

from matching import wait_for_subscribers

VERSION = 4
# The stamp's epoch: 2015-01-01 00:00 UTC, in Unix seconds; the unit is 10 us.
EPOCH_2015 = 1420070400
# This script's link id: its own stamp sequence, apart from the bridge's (0) and estop's (1).
LINK = 9


def read_key(path):
    """The one key of a key file: lines `<64 hex digits> [name]`, `#` comments."""
    keys = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                keys.append(bytes.fromhex(line.split()[0]))
    assert len(keys) == 1, f"{path}: {len(keys)} keys"
    return keys[0]


def key_id(secret):
    return hashlib.sha256(b"batwing key id" + secret).digest()[:16]


def id_text(owner):
    """An owner id as the rig prints it: the bytes as a little-endian u128 in hex."""
    return format(int.from_bytes(owner, "little"), "x")


def id_bytes(text):
    return int(text, 16).to_bytes(16, "little")


def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


class Signer:
    def __init__(self, secret):
        self.secret = secret
        self.last = 0

    def frame(self, key_expr, message):
        now = int((time.time() - EPOCH_2015) * 1e5)
        self.last = max(now, self.last + 1)
        trailer_head = bytes([LINK]) + self.last.to_bytes(6, "little")
        mac = hmac.new(self.secret, digestmod=hashlib.sha256)
        mac.update(key_expr.encode() + bytes([0, VERSION]) + message + trailer_head)
        body = message + trailer_head + mac.digest()[:16]
        crc = zlib.crc32(bytes([VERSION]) + body)
        return bytes([VERSION]) + struct.pack("<I", crc) + body


def main():
    config, keyfile, rig, owner_arg, rounds = sys.argv[1:6]
    secret = read_key(keyfile)
    own = key_id(secret)
    owner = own if owner_arg == "self" else id_bytes(owner_arg)
    signer = Signer(secret)
    base = f"batwing/rig/{rig}"
    session = zenoh.open(zenoh.Config.from_file(config))
    sent = 0
    try:
        # One publisher per key, with the bridge's command QoS (never dropped under
        # congestion), each waited on until the rig's subscriber is known to the session.
        publishers = {
            suffix: session.declare_publisher(
                f"{base}/{suffix}",
                congestion_control=zenoh.CongestionControl.BLOCK,
                priority=zenoh.Priority.REAL_TIME, express=True)
            for suffix in ("arm", "cmd/motor", "heartbeat")
        }
        wait_for_subscribers(publishers.values())
        for seq in range(1, int(rounds) + 1):
            head = varint(seq) + owner
            frames = [
                ("arm", head + b"\x01"),
                ("cmd/motor", head + struct.pack("<ff", 14.35, 50.0) + b"\x00"),
                ("heartbeat", head + varint(0)),
                ("arm", head + b"\x00"),
            ]
            for suffix, message in frames:
                key = f"{base}/{suffix}"
                publishers[suffix].put(signer.frame(key, message))
                sent += 1
                time.sleep(0.02)
        # Let the puts leave before the session closes.
        time.sleep(0.5)
    finally:
        session.close()
    print(json.dumps({"key_id": id_text(own), "sent": sent}))


main()
