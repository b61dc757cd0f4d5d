#!/usr/bin/python3
"""Hardens the C++ decoders lcm-gen (1.3.1) writes, in place, before anything
compiles them. As generated, a decoder sizes an array from the count a message
claims before it checks that the message holds that many elements, so one
garbled datagram can ask for gigabytes; and it takes a string's length from the
message and subtracts one from it, which overflows for the most negative
length. Each element takes at least one byte on the wire, and a string's
length counts its terminating NUL, so:

  - before `this->X.resize(this->N);`  a check that 0 <= N <= the bytes left;
  - `if(LEN > maxlen - pos) return -1;` becomes `if(LEN <= 0 || LEN > maxlen - pos) return -1;`.

The fuzzers found both (tests/fuzz; GeneratedDecoders.* keep them fixed).

    harden_decoders.py DIR_OF_GENERATED_HEADERS
"""
import pathlib
import re
import sys

RESIZE = re.compile(r"^(\s*)this->(\w+)\.resize\(this->(\w+)\);$", re.M)
STRING = re.compile(r"if\((__\w+)\s*>\s*maxlen - pos\) return -1;")


def harden(text):
    text = RESIZE.sub(lambda m: f"{m.group(1)}if(this->{m.group(3)} < 0 || this->{m.group(3)} > maxlen - pos) return -1;\n"
                                f"{m.group(1)}this->{m.group(2)}.resize(this->{m.group(3)});", text)
    return STRING.sub(lambda m: f"if({m.group(1)} <= 0 || {m.group(1)} > maxlen - pos) return -1;", text)


def main():
    for path in sorted(pathlib.Path(sys.argv[1]).glob("*.hpp")):
        text = path.read_text()
        hardened = harden(text)
        if hardened != text:
            path.write_text(hardened)


if __name__ == "__main__":
    main()
