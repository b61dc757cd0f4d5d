#!/usr/bin/python3
"""Hardens the C++ decoders lcm-gen (1.3.1) writes, in place, before anything
compiles them. As generated, a decoder sizes an array from the count a message
claims before it checks that the message holds that many elements, so one
garbled datagram can ask for gigabytes; and it takes a string's length from the
message and subtracts one from it, which overflows for the most negative
length. Each element takes at least troupe_lcm_wire::minimum_bytes of its type
on the wire (lcm_wire_minimum.hpp: a robot's readings in a bundle, 156 bytes),
and a string's length counts its terminating NUL, so:

  - before `this->X.resize(this->N);`  a check that 0 <= N and that N elements
    of X's type fit in the bytes left (a count of one-byte elements would let a
    64 kB bundle claim 65,000 readings, 21 MB in memory);
  - `if(LEN > maxlen - pos) return -1;` becomes `if(LEN <= 0 || LEN > maxlen - pos) return -1;`;
  - the header includes lcm_wire_minimum.hpp;
  - `decode`'s fingerprint starts at 0: read only after a successful read of it, but
    gcc's -Wmaybe-uninitialized cannot see that and warned in every file that decodes.

A resize it cannot bound (an array of arrays, whose rows may be empty) stops the
build, naming the header, rather than leaving a decoder unchecked.

The fuzzers found both (tests/fuzz; GeneratedDecoders.* keep them fixed).

    harden_decoders.py DIR_OF_GENERATED_HEADERS
"""
import pathlib
import re
import sys

RESIZE = re.compile(r"^([ \t]*)this->(\w+)\.resize\(this->(\w+)\);$", re.M)
ANY_RESIZE = re.compile(r"^[ \t]*(.*)\.resize\(", re.M)
STRING = re.compile(r"if\((__\w+)\s*>\s*maxlen - pos\) return -1;")
CORETYPES = "#include <lcm/lcm_coretypes.h>\n"


def checked_resize(m):
    indent, array, count = m.group(1), m.group(2), m.group(3)
    element = f"decltype(this->{array})::value_type"
    return (f"{indent}if(this->{count} < 0 || this->{count} > (maxlen - pos) / troupe_lcm_wire::minimum_bytes<{element}>()) return -1;\n"
            f"{indent}this->{array}.resize(this->{count});")


def harden(text):
    hardened = RESIZE.sub(checked_resize, text)
    hardened = STRING.sub(lambda m: f"if({m.group(1)} <= 0 || {m.group(1)} > maxlen - pos) return -1;", hardened)
    if hardened != text:
        hardened = hardened.replace(CORETYPES, CORETYPES + '#include "lcm_wire_minimum.hpp"\n', 1)
    return hardened.replace("    int64_t msg_hash;\n", "    int64_t msg_hash = 0;\n")


def unchecked(text):
    """The resizes that harden() left as they were: an array of arrays (its rows are not this->X)."""
    lines = text.splitlines()
    return [line.strip() for k, line in enumerate(lines)
            if ANY_RESIZE.match(line) and not (k > 0 and "minimum_bytes" in lines[k - 1])]


def main():
    for path in sorted(pathlib.Path(sys.argv[1]).glob("*.hpp")):
        text = path.read_text()
        hardened = harden(text)
        left = unchecked(hardened)
        if left:
            sys.exit(f"harden_decoders.py: {path.name}: an array this script cannot bound (an array of arrays?): {left[0]}")
        if hardened != text:
            path.write_text(hardened)


if __name__ == "__main__":
    main()
