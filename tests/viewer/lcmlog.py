"""Reads an LCM event log (lcm-logger's format) and decodes troupe's
messages with the Python types lcm-gen made (they need no LCM binding)."""
import struct

SYNC = 0xEDA1DA01


def events(path):
    """Yields (channel, data bytes, timestamp in microseconds) for every event."""
    with open(path, "rb") as f:
        while True:
            head = f.read(28)
            if len(head) < 28:
                return
            sync, _eventnum, timestamp, channel_len, data_len = struct.unpack(">IqqII", head)
            if sync != SYNC:
                raise ValueError(f"{path}: not an LCM log (bad sync word)")
            channel = f.read(channel_len).decode()
            yield channel, f.read(data_len), timestamp


def snapshots(path, prefix="TROUPE"):
    """Every world_snapshot_t of the log, in order."""
    from troupe_lcm import world_snapshot_t
    return [world_snapshot_t.decode(data) for channel, data, _ in events(path) if channel == prefix + "/WORLD"]


def geometry(path, prefix="TROUPE"):
    from troupe_lcm import world_geometry_t
    for channel, data, _ in events(path):
        if channel == prefix + "/GEOMETRY":
            return world_geometry_t.decode(data)
    return None
