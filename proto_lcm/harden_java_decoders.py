#!/usr/bin/python3
"""Hardens the Java decoders lcm-gen (1.3.1) writes for the jar lcm-spy and Java
clients use, in place, before javac compiles them. As generated, a decoder
allocates an array of the size a message claims (`new float[(int) count]`) and a
string of the length it claims (`new char[ins.readInt()-1]`) before reading a
byte of either, so one garbled datagram can ask a JVM for gigabytes (or throw
NegativeArraySizeException). In each `_decodeRecursive`:

  - before `this.X = new T[(int) N];` with N a field: a check that 0 <= N and,
    when the bytes come from a message (lcm.lcm.LCMDataInputStream: the
    byte[] constructor, LCM's subscriptions, lcm-spy), that N elements of T's
    fewest bytes fit in what is left of it (from another DataInput only the
    sign can be checked);
  - a string's length must be at least 1 (it counts the terminating NUL) and
    fit in what is left.

Either failing throws java.io.EOFException (an IOException) naming the type and
field: what the decoder throws for a message cut short anyway. An element's
fewest bytes come from the .lcm files: a number's size, 5 for a string (its
length and NUL), and for a struct its fields with every variable-length array
empty (at least 1). An array of arrays with a size taken from the message stops
the build (none in troupe), and so does any allocation from the message left
without its check. The C++ decoders have the same bounds (harden_decoders.py).

    harden_java_decoders.py DIR_OF_GENERATED_JAVA FILE.lcm...
"""
import pathlib
import re
import sys

PRIMITIVE_BYTES = {"int8_t": 1, "byte": 1, "boolean": 1, "int16_t": 2, "int32_t": 4, "float": 4,
                   "int64_t": 8, "double": 8, "string": 5}
JAVA_BYTES = {"byte": 1, "boolean": 1, "short": 2, "int": 4, "float": 4, "long": 8, "double": 8, "String": 5}
FIELD = re.compile(r"^\s*([\w.]+)\s+(\w+)((?:\s*\[\s*\w+\s*\])*)\s*;\s*$")
STRUCT = re.compile(r"struct\s+(\w+)\s*\{(.*?)\}", re.S)
DECODE = re.compile(r"public void _decodeRecursive\(DataInput ins\) throws IOException\s*\{(.*?)\n    \}\n", re.S)
# An array allocated in a decoder: its element type and every size, e.g. `this.cells = new float[(int) rows][(int) 3];`.
ARRAY = re.compile(r"^([ \t]*)this\.(\w+) = new ([\w.]+)((?:\[\(int\) \w+\])+);$", re.M)
SIZES = re.compile(r"\[\(int\) (\w+)\]")
STRING = re.compile(r"__strbuf = new char\[ins\.readInt\(\)-1\];(.*?this\.(\w+)(?:\[\w+\])* = new String\(__strbuf\);)")
FROM_MESSAGE = "ins instanceof lcm.lcm.LCMDataInputStream"
LEFT = "((lcm.lcm.LCMDataInputStream) ins).available()"


class Unbounded(Exception):
    pass


def structs(lcm_files):
    """Each struct's fields as (type, dimensions), by name."""
    out = {}
    for path in lcm_files:
        text = re.sub(r"//[^\n]*|/\*.*?\*/", "", pathlib.Path(path).read_text(), flags=re.S)
        for name, body in STRUCT.findall(text):
            fields = []
            for line in body.split(";"):
                line = line.strip()
                if not line or line.startswith("const "):
                    continue
                m = FIELD.match(line + ";")
                if not m:
                    raise Unbounded(f"{path}: cannot read the field '{line}'")
                fields.append((m.group(1).split(".")[-1], re.findall(r"\[\s*(\w+)\s*\]", m.group(3))))
            out[name] = fields
    return out


def fewest_bytes(name, table, seen=()):
    """The fewest bytes a value of this .lcm type takes on the wire."""
    if name in PRIMITIVE_BYTES:
        return PRIMITIVE_BYTES[name]
    if name in seen:
        raise Unbounded(f"the struct '{name}' holds itself")
    if name not in table:
        raise Unbounded(f"no .lcm struct '{name}'")
    total = 0
    for type_name, dims in table[name]:
        if any(not d.isdigit() for d in dims):
            continue  # a variable-length array may be empty
        count = 1
        for d in dims:
            count *= int(d)
        total += count * fewest_bytes(type_name, table, seen + (name,))
    return max(1, total)  # as lcm_wire_minimum.hpp: an empty struct still bounds a count


def element_bytes(java_type, table):
    if java_type in JAVA_BYTES:
        return JAVA_BYTES[java_type]
    return fewest_bytes(java_type.split(".")[-1], table)


def sized_from_message(m):
    """An ARRAY match's sizes, when one of them is a field of the message (not a number)."""
    sizes = SIZES.findall(m.group(4))
    return sizes if not all(size.isdigit() for size in sizes) else []


def harden_decoder(body, type_name, table):
    def array(m):
        indent, field, java_type = m.group(1), m.group(2), m.group(3)
        sizes = sized_from_message(m)
        if not sizes:
            return m.group(0)  # a fixed size, not the message's
        if len(sizes) > 1:
            raise Unbounded(f"{type_name}.{field}: an array of arrays sized from the message cannot be bounded")
        count, least = sizes[0], element_bytes(java_type, table)
        # Divided, not multiplied: an int64 count times the element's bytes could overflow.
        return (f"{indent}if ({count} < 0 || ({FROM_MESSAGE} && {count} > {LEFT} / {least}))\n"
                f"{indent}    throw new java.io.EOFException({guard_text(type_name, field, 'a count')} + {count});\n"
                f"{m.group(0)}")

    def string(m):
        field = m.group(2)
        return ("{ final int __len = ins.readInt(); "
                f"if (__len <= 0 || ({FROM_MESSAGE} && __len > {LEFT})) "
                f"throw new java.io.EOFException({guard_text(type_name, field, 'a string length')} + __len); "
                "__strbuf = new char[__len-1]; }" + m.group(1))

    return STRING.sub(string, ARRAY.sub(array, body))


def guard_text(type_name, field, what):
    return f'"{type_name}.{field}: the message cannot hold {what} of "'


def harden(text, type_name, table):
    if len(DECODE.findall(text)) != 1:
        raise Unbounded("not one _decodeRecursive(DataInput) as lcm-gen 1.3.1 writes it")
    return DECODE.sub(lambda m: m.group(0).replace(m.group(1), harden_decoder(m.group(1), type_name, table)), text)


def left_unchecked(text, type_name):
    """The allocations from a message that harden() left without their own check just before them."""
    body = DECODE.search(text).group(1)
    lines = body.splitlines()
    left = []
    for k, line in enumerate(lines):
        m = ARRAY.match(line)
        if not m or not sized_from_message(m):
            continue
        if k < 2 or guard_text(type_name, m.group(2), "a count") not in lines[k - 1] or "if (" not in lines[k - 2]:
            left.append(line.strip())
    # A string sized from the message anywhere in the file, other than through the checked length.
    # (The encoders' `new char[this.X.length()]` are sized from the object being sent.)
    left += [f"new char[{rest}..." for rest in re.findall(r"new char\[(.{0,24})", text)
             if not rest.startswith("__len-1]") and not rest.startswith("this.")]
    return left


def main():
    table = structs(sys.argv[2:])
    for path in sorted(pathlib.Path(sys.argv[1]).glob("*.java")):
        text = path.read_text()
        try:
            hardened = harden(text, path.stem, table)
        except Unbounded as e:
            sys.exit(f"harden_java_decoders.py: {path.name}: {e}")
        # Every allocation sized from a message is checked, or the build stops.
        for line in left_unchecked(hardened, path.stem):
            sys.exit(f"harden_java_decoders.py: {path.name}: '{line}' is left unchecked")
        if hardened != text:
            path.write_text(hardened)


if __name__ == "__main__":
    main()
