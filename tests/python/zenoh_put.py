"""Puts COUNT payloads that are not BatWing messages on each KEY, as a Zenoh client opened
from CONFIG (a JSON5 file), then closes. The netns test uses it for an observer's attempt
to command the rig (the router must refuse it) and for the bridge role's control puts (the
router must pass them: the rig counts them as dropped payloads).

    python zenoh_put.py CONFIG COUNT KEY [KEY ...]

It first waits until every KEY has a matching subscriber that the session knows of
(matching.py): otherwise a put could be lost before it reaches the router whose access
control is under test.
"""
import sys
import time

import zenoh

from matching import wait_for_subscribers

config, count, keys = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
session = zenoh.open(zenoh.Config.from_file(config))
try:
    publishers = [session.declare_publisher(key) for key in keys]
    wait_for_subscribers(publishers)
    for publisher in publishers:
        for _ in range(count):
            publisher.put(b"not a batwing payload")
    # Let the puts leave before the session closes.
    time.sleep(0.5)
finally:
    session.close()
print(f"put {count} x {len(keys)} keys")
