"""Waiting for a Zenoh publisher's subscribers, shared by the test scripts that put.

A new client session may not yet know the subscribers the router has, and a put that the
session routes to no subscriber is lost. A script that must reach the rig's subscribers
therefore waits until each of its publishers has a match before it puts.
"""
import sys
import time

# How long to wait for every publisher's match, s.
TIMEOUT_S = 10


def wait_for_subscribers(publishers):
    """Returns once every publisher in `publishers` has a matching subscriber; exits the
    script with an error naming the first key expression still unmatched after TIMEOUT_S."""
    deadline = time.monotonic() + TIMEOUT_S
    for publisher in publishers:
        while not publisher.matching_status.matching:
            if time.monotonic() > deadline:
                sys.exit(f"no subscriber of {publisher.key_expr} within {TIMEOUT_S} s")
            time.sleep(0.01)
