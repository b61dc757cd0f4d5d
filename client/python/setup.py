# The wire types are not copied into this package: they are generated at build
# time from the project's one source, proto_lcm/*.lcm, with lcm-gen (PyPI's lcm
# ships it; Debian's liblcm-bin has it too). TROUPE_PROTO_DIR points elsewhere.
import glob
import os
import shutil
import subprocess
import sysconfig

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))


def proto_dir():
    d = os.environ.get("TROUPE_PROTO_DIR") or os.path.join(HERE, "..", "..", "proto_lcm")
    files = sorted(glob.glob(os.path.join(d, "*.lcm")))
    if not files:
        raise SystemExit(f"troupe-client: no .lcm files in {os.path.abspath(d)} "
                         "(build from the troupe source tree, or set TROUPE_PROTO_DIR)")
    return files


def lcm_gen():
    for candidate in (shutil.which("lcm-gen"), os.path.join(sysconfig.get_path("scripts"), "lcm-gen"), "/usr/bin/lcm-gen"):
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    raise SystemExit("troupe-client: lcm-gen not found (pip install lcm, or apt-get install liblcm-bin)")


def study_worlds():
    """The study's four arenas (worlds/env1-4.yaml), packaged for troupe.envs' default world."""
    d = os.environ.get("TROUPE_WORLDS_DIR") or os.path.join(HERE, "..", "..", "worlds")
    files = [os.path.join(d, f"env{i}.yaml") for i in range(1, 5)]
    missing = [f for f in files if not os.path.isfile(f)]
    if missing:
        raise SystemExit(f"troupe-client: the study's worlds are missing: {missing} (build from the troupe source tree, "
                         "or set TROUPE_WORLDS_DIR)")
    return files


class BuildWithTypes(build_py):
    def run(self):
        super().run()
        subprocess.check_call([lcm_gen(), "--python", "--ppath", self.build_lib] + proto_dir())
        worlds = os.path.join(self.build_lib, "troupe", "worlds")
        os.makedirs(worlds, exist_ok=True)
        for f in study_worlds():
            shutil.copy(f, worlds)


setup(packages=["troupe", "troupe.envs", "troupe.examples"], package_dir={"troupe.examples": "examples"},
      cmdclass={"build_py": BuildWithTypes})
