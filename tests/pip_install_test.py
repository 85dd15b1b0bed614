#!/usr/bin/env python3
"""`pip install` of the repository into a fresh venv, then the module used from there.

    pip_install_test.py --source REPO --work DIR [--build-dir BUILD]

The venv sees the system's packages (--system-site-packages: numpy, setuptools, wheel) and
pip works offline (--no-index --no-build-isolation). With --build-dir the module comes from
that build folder's skelgraph_python target (SKELGRAPH_PIP_BUILD_DIR, see setup.py), else
pip configures and compiles it from scratch. Everything runs in DIR, outside the source
tree, so `import skelgraph` can only find the installed module.
"""

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

CHECK = """
import sys
import skelgraph
assert skelgraph.__file__.startswith(sys.prefix), skelgraph.__file__
scene = skelgraph.generate_scene("maze", size=15)
graph = skelgraph.build(scene["points"], scene["preset"], bounds=scene["bounds"])
print(f"{skelgraph.__file__}: {len(graph.vertices)} vertices, {len(graph.edges)} edges")
sys.exit(0 if len(graph.vertices) > 0 and len(graph.edges) > 0 else 1)
"""


def step(name, args, **kwargs):
    t0 = time.perf_counter()
    subprocess.run(args, check=True, **kwargs)
    print(f"pip_install_test: {name}: {time.perf_counter() - t0:.1f} s", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True, type=Path)
    parser.add_argument("--work", required=True, type=Path)
    parser.add_argument("--build-dir", type=Path)
    args = parser.parse_args()

    work = args.work.resolve()
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    env["SKELGRAPH_PIP_BUILD_BASE"] = str(work / "setuptools")
    if args.build_dir:
        env["SKELGRAPH_PIP_BUILD_DIR"] = str(args.build_dir.resolve())

    venv = work / "venv"
    python = venv / "bin" / "python"
    step("venv", [sys.executable, "-m", "venv", "--system-site-packages", str(venv)], cwd=work)
    pip = [str(python), "-m", "pip", "install", "--no-index", "--no-build-isolation",
           "--no-cache-dir", str(args.source.resolve())]
    step("pip install", pip, cwd=work, env=env)
    step("import and build", [str(python), "-c", CHECK], cwd=work, env=env)


if __name__ == "__main__":
    main()
