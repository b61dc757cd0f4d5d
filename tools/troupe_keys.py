"""What `troupe-run keys` says, for troupe's Python tools: the algorithms of the
controllers' one table (in its order, with each one's title, keys and reported
values) and every world and parameter key (unit, range, default). The tools
take algorithm names and keys from here, never from a list of their own, so an
algorithm added to the table reaches them with no edit.
"""

import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_BIN = os.path.join(ROOT, "build", "bin")


class KeysError(Exception):
    pass


class Keys:
    def __init__(self, doc):
        self.keys = {k["key"]: k for k in doc["keys"]}
        self.algorithms = {a["name"]: a for a in doc["algorithms"]}  # in the table's order

    @property
    def names(self):
        return list(self.algorithms)

    def keys_of(self, algorithm):
        """The algorithm's own keys, as troupe-run keys gives each."""
        return [self.keys[k] for k in self.algorithms[algorithm]["keys"]]

    def title(self, algorithm):
        return self.algorithms[algorithm]["title"]

    def short(self, algorithm):
        """A short label: the initials of the name's parts (S, T, P, RT), or the name when two would share one."""
        def initials(name):
            return "".join(part[:1].upper() for part in name.split("_"))
        mine = initials(algorithm)
        return mine if [initials(a) for a in self.names].count(mine) == 1 else algorithm


def load(bin_dir=None):
    """Runs BIN/troupe-run keys; KeysError says why when it cannot."""
    bin_dir = bin_dir or DEFAULT_BIN
    exe = os.path.join(bin_dir, "troupe-run")
    if not os.access(exe, os.X_OK):
        raise KeysError(f"no troupe-run in {bin_dir} (build first: tools/troupe build, or give --bin)")
    p = subprocess.run([exe, "keys"], capture_output=True, text=True)
    if p.returncode != 0:
        raise KeysError(f"{exe} keys exited {p.returncode}: {p.stderr.strip()}")
    return Keys(json.loads(p.stdout))
