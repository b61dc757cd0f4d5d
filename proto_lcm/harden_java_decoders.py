#!/usr/bin/python3
"""Hardens the Java decoders lcm-gen (1.3.1) writes for the jar lcm-spy and Java
clients use, in place, before javac compiles them. As generated, a decoder
allocates an array of the size a message claims (`new float[(int) count]`) and a
string of the length it claims (`new char[ins.readInt()-1]`) before reading a
byte of either, so one garbled datagram can ask a JVM for gigabytes (or throw
NegativeArraySizeException). In each `_decodeRecursive`:

  - before `this.X = new T[(int) N];` with N a field: a check that 0 <= N and,
    when the bytes come from a message (lcm.lcm.LCMDataInputStream, as LCM's
    subscriptions and lcm-spy hand them over), that N elements of T's fewest
    bytes fit in what is left of it;
  - a string's length must be at least 1 (it counts the terminating NUL) and
    fit in what is left.

Either failing throws java.io.IOException naming the type and field, which is
what the decoder throws for a message cut short anyway. An element's fewest
bytes come from the .lcm files: a number's size, 5 for a string (its length and
NUL), and for a struct its fields with every variable-length array empty. An
array of arrays with a variable dimension stops the build (none in troupe).
The C++ decoders have the same bounds (harden_decoders.py).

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
ARRAY = re.compile(r"^([ \t]*)this\.(\w+) = new ([\w.]+)\[\(int\) ([A-Za-z_]\w*)\](\[[^\]]*\])*;$", re.M)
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
    if name not in table or name in seen:
        raise Unbounded(f"no .lcm struct '{name}'")
    total = 0
    for type_name, dims in table[name]:
        if any(not d.isdigit() for d in dims):
            continue  # a variable-length array may be empty
        count = 1
        for d in dims:
            count *= int(d)
        total += count * fewest_bytes(type_name, table, seen + (name,))
    return total


def element_bytes(java_type, table):
    if java_type in JAVA_BYTES:
        return JAVA_BYTES[java_type]
    return fewest_bytes(java_type.split(".")[-1], table)


def harden_decoder(body, type_name, table):
    def array(m):
        indent, field, java_type, count, more = m.group(1), m.group(2), m.group(3), m.group(4), m.group(5)
        if more:
            raise Unbounded(f"{type_name}.{field}: an array of arrays cannot be bounded by its first count")
        least = element_bytes(java_type, table)
        return (f"{indent}if ({count} < 0 || ({FROM_MESSAGE} && (long) {count} * {least} > {LEFT}))\n"
                f"{indent}    throw new IOException(\"troupe_lcm.{type_name}.{field}: a count of \" + {count} + \" is more than the message holds\");\n"
                f"{m.group(0)}")

    def string(m):
        field = m.group(2)
        return ("{ final int __len = ins.readInt(); "
                f"if (__len <= 0 || ({FROM_MESSAGE} && __len > {LEFT})) "
                f"throw new IOException(\"troupe_lcm.{type_name}.{field}: a string length of \" + __len + \" is more than the message holds\"); "
                "__strbuf = new char[__len-1]; }" + m.group(1))

    return STRING.sub(string, ARRAY.sub(array, body))


def harden(text, type_name, table):
    return DECODE.sub(lambda m: m.group(0).replace(m.group(1), harden_decoder(m.group(1), type_name, table)), text)


def main():
    table = structs(sys.argv[2:])
    for path in sorted(pathlib.Path(sys.argv[1]).glob("*.java")):
        text = path.read_text()
        try:
            hardened = harden(text, path.stem, table)
        except Unbounded as e:
            sys.exit(f"harden_java_decoders.py: {path.name}: {e}")
        # Every allocation sized from a message is checked, or the build stops.
        for body in DECODE.findall(hardened):
            for m in ARRAY.finditer(body):
                if "more than the message holds" not in body[max(0, m.start() - 300):m.start()]:
                    sys.exit(f"harden_java_decoders.py: {path.name}: '{m.group(0).strip()}' is left unchecked")
            if "new char[ins.readInt()-1]" in body:
                sys.exit(f"harden_java_decoders.py: {path.name}: a string decoder is left unchecked")
        if hardened != text:
            path.write_text(hardened)


if __name__ == "__main__":
    main()
