"""The trial's secret: a MAC on every message a robot or a supervisor sends (docs/PROTOCOL.md, "Authentication").

The MAC is HMAC-SHA256, keyed with the secret file's text (trailing whitespace
removed), over the message encoded with mac_size = 0 and an empty mac; the
message's own fields (trial id, step, robot, and for supervisor messages a
sender and a sequence number) are what bind it to one trial, step and robot.
"""
import hashlib
import hmac
import os
import stat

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
