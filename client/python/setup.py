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


class BuildWithTypes(build_py):
    def run(self):
        super().run()
        subprocess.check_call([lcm_gen(), "--python", "--ppath", self.build_lib] + proto_dir())


setup(packages=["troupe", "troupe.examples"], package_dir={"troupe.examples": "examples"},
      cmdclass={"build_py": BuildWithTypes})
