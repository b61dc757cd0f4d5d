"""The trial's secret: a MAC on every message a robot or a supervisor sends (docs/PROTOCOL.md, "Authentication").

The MAC is HMAC-SHA256, keyed with the secret file's bytes (trailing spaces, tabs,
CRs and LFs removed), over the message encoded with mac_size = 0 and an empty mac; the
message's own fields (trial id, step, robot, and for supervisor messages a
sender and a sequence number) are what bind it to one trial, step and robot.

What the server sends robots (DATA, STATUS, ATTACH_REPLY) has no mac field: with a
secret its 32-byte MAC follows the message's bytes in the datagram (take_signed;
docs/PROTOCOL.md, "Signed server messages"). The server's DETACH is signed in its
own mac field, as a robot's is (verify).
"""
import hashlib
import hmac
import os
import stat

from .wire import decode_or_none

MAC_BYTES = 32
MIN_SECRET_BYTES = 16
MAX_SECRET_FILE_BYTES = 4096  # as the C++ side reads it (common/input_file.hpp)


def read_secret(path: str) -> bytes:
    """The key in a secret file, checked as troupe-server checks it: a regular file of at most
    4096 bytes (a FIFO or /dev/zero is refused at once), owned by this user and readable by it alone."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | os.O_NOCTTY)  # a FIFO must not block the open
    except OSError as e:
        raise ValueError(f"the secret file '{path}': cannot open: {e.strerror}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"the secret file '{path}' is not a regular file")
        if st.st_size > MAX_SECRET_FILE_BYTES:
            raise ValueError(f"the secret file '{path}' is {st.st_size} bytes; at most {MAX_SECRET_FILE_BYTES} are read")
        if st.st_uid != os.geteuid():
            raise ValueError(f"the secret file '{path}' belongs to user {st.st_uid}, not to this process's user "
                             f"({os.geteuid()}); a secret is taken only from its owner's file")
        if st.st_mode & 0o077:
            raise ValueError(f"the secret file '{path}' has mode {stat.S_IMODE(st.st_mode):04o}: others than its owner "
                             f"may read it, so it is refused (run chmod 600 {path})")
        data = b""
        while len(data) <= MAX_SECRET_FILE_BYTES:
            chunk = os.read(fd, 65536)
            if not chunk:
                break
            data += chunk
        if len(data) > MAX_SECRET_FILE_BYTES:
            raise ValueError(f"the secret file '{path}' is over {MAX_SECRET_FILE_BYTES} bytes")
    finally:
        os.close(fd)
    key = data.rstrip(b" \t\r\n")  # as the C++ side reads it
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


def verify(msg, key: bytes) -> bool:
    """Whether msg's own mac (mac_size and mac fields) is the key's; True without a key."""
    if not key:
        return True
    if msg.mac_size != MAC_BYTES or len(msg.mac) != MAC_BYTES:
        return False
    mac = bytes(msg.mac)
    msg.mac_size, msg.mac = 0, b""
    try:
        expected = hmac.new(key, msg.encode(), hashlib.sha256).digest()
    finally:
        msg.mac_size, msg.mac = MAC_BYTES, mac
    return hmac.compare_digest(expected, mac)


# What take_signed made of a server message.
TAKEN, UNSIGNED, BAD_MAC, GARBLED = "taken", "unsigned", "bad_mac", "garbled"


def with_mac(msg, key: bytes) -> bytes:
    """msg's LCM bytes followed by their MAC (as the server sends DATA, STATUS and ATTACH_REPLY); no key: the bytes alone."""
    raw = msg.encode()
    return raw + hmac.new(key, raw, hashlib.sha256).digest() if key else raw


def take_signed(kind, raw: bytes, key: bytes):
    """(message, verdict) for a server message that, with a key, carries its MAC after it.

    TAKEN: decoded, and with a key exactly MAC_BYTES followed it and verified; UNSIGNED: a whole
    message and nothing after it; BAD_MAC: other bytes after it; GARBLED: not a message of kind.
    Without a key whatever follows the message is passed over (LCM's decoders do so)."""
    if key and len(raw) > MAC_BYTES:
        body, mac = raw[:-MAC_BYTES], raw[-MAC_BYTES:]
        if hmac.compare_digest(hmac.new(key, body, hashlib.sha256).digest(), mac):
            msg = decode_or_none(kind, body)
            if msg is not None:
                return msg, TAKEN
    msg = decode_or_none(kind, raw)
    if msg is None:
        return None, GARBLED
    if not key:
        return msg, TAKEN
    return msg, UNSIGNED if len(msg.encode()) == len(raw) else BAD_MAC
