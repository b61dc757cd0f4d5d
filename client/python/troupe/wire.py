"""Decoding what arrives: a message, or None for bytes that are not one."""
import struct


def decode_or_none(kind, raw):
    """kind.decode(raw), or None when the bytes are garbled or of another type: ignored, never raised."""
    try:
        return kind.decode(raw)
    except (ValueError, struct.error):
        return None
