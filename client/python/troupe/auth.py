"""The trial's secret: a MAC on every message a robot or a supervisor sends (docs/PROTOCOL.md, "Authentication").

The MAC is HMAC-SHA256, keyed with the secret file's text (trailing whitespace
removed), over the message encoded with mac_size = 0 and an empty mac; the
message's own fields (trial id, step, robot, and for supervisor messages a
sender and a sequence number) are what bind it to one trial, step and robot.
"""
import hashlib
import hmac

MAC_BYTES = 32
MIN_SECRET_BYTES = 16


def read_secret(path: str) -> bytes:
    with open(path, "rb") as f:
        key = f.read().rstrip(b" \t\r\n")  # as the C++ side reads it
    if len(key) < MIN_SECRET_BYTES:
        raise ValueError(f"the secret in {path} is {len(key)} bytes; at least {MIN_SECRET_BYTES} are needed")
    return key


def sign(msg, key: bytes):
    """Sets msg.mac (an LCM message with mac_size and mac fields) for key; no key leaves it empty."""
    msg.mac_size = 0
    msg.mac = b""
    if key:
        msg.mac = hmac.new(key, msg.encode(), hashlib.sha256).digest()
        msg.mac_size = MAC_BYTES
    return msg
