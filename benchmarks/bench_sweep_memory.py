"""Peak memory of `argitasuna sweep` at the app's own limits (issue 21): each case is the
real command in a fresh process, which prints its peak resident memory (VmHWM: what the
kernel saw, native memory included) and, for the mesh sweep, what the mesh cache holds.

    .venv/bin/python benchmarks/bench_sweep_memory.py [--case sheet,mesh,render,apng,gif,webp]
                                                      [--limit-gib 2.5]

  render  one 2048x2048 frame of lesson 07 (the renderer's own peak, for scale)
  sheet   sweep 07 --size 2048x2048 --sheet 8x4 --label: 32 frames at MAX_PIXELS, a
          16420x9008 sheet (148 million pixels)
  mesh    sweep 07 of mesh_params.segments 40000..40023 over 24 frames at 64x64 (24 spheres
          of ~70 MB each)
  apng, gif, webp  32 frames of 2048x2048 as an animation (slow: a minute or more each)

--limit-gib runs each case under that address-space limit (RLIMIT_AS) as well, the way the
issue found the sheet dying with a MemoryError under 2.5 GiB.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHININESS = "objects[0].material.shininess=1:128:log"

CASES = {
    "render": ["render", "07", "--size", "2048x2048", "-o", "{out}/one.png"],
    "sheet": ["sweep", "07", "--set", SHININESS, "--size", "2048x2048", "--sheet", "8x4",
              "--label", "-o", "{out}/sheet.png"],
    "mesh": ["sweep", "07", "--set", "objects[0].mesh_params.segments=40000:40023",
             "--frames", "24", "--size", "64x64", "-o", "{out}/mesh.gif"],
    "apng": ["sweep", "07", "--set", SHININESS, "--size", "2048x2048", "--frames", "32",
             "--label", "-o", "{out}/anim.png"],
    "gif": ["sweep", "07", "--set", SHININESS, "--size", "2048x2048", "--frames", "32",
            "--label", "-o", "{out}/anim.gif"],
    "webp": ["sweep", "07", "--set", SHININESS, "--size", "2048x2048", "--frames", "32",
             "--label", "-o", "{out}/anim.webp"],
}

# Run in the child: the command, then its peak and the mesh cache's bytes on stderr.
CHILD = """
import sys
from app.cli import main
from app.core import mesh
code = main(sys.argv[1:])
hwm = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM:"))
print(f"PEAK {hwm} {mesh.cached_nbytes()} {len(mesh._CACHE)}", file=sys.stderr)
sys.exit(code)
"""


def run(name: str, limit_gib: float | None) -> None:
    with tempfile.TemporaryDirectory(prefix="argitasuna-bench-") as out:
        argv = [a.replace("{out}", out) for a in CASES[name]]

        def limit() -> None:
            if limit_gib:
                n = int(limit_gib * (1 << 30))
                resource.setrlimit(resource.RLIMIT_AS, (n, n))

        env = {**os.environ, "PYTHONPATH": str(ROOT)}
        env.pop("DISPLAY", None)
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, "-c", CHILD, *argv], cwd=ROOT, env=env,
                           capture_output=True, text=True, preexec_fn=limit)
        seconds = time.perf_counter() - t0
        peak = [line for line in r.stderr.splitlines() if line.startswith("PEAK ")]
        under = f" under RLIMIT_AS {limit_gib:g} GiB" if limit_gib else ""
        if r.returncode != 0 or not peak:
            last = (r.stderr.strip().splitlines() or ["?"])[-1]
            print(f"{name:7s} exit {r.returncode}{under} after {seconds:.0f} s: {last}")
            return
        kb, cached, entries = (int(v) for v in peak[-1].split()[1:])
        size = sum(p.stat().st_size for p in Path(out).iterdir())
        print(f"{name:7s} peak {kb / 1024:7.0f} MiB{under}  mesh cache {cached / 2**20:5.0f} "
              f"MiB in {entries} meshes  file {size / 2**20:6.1f} MiB  {seconds:5.0f} s  "
              f"{r.stdout.strip()}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", default="render,sheet,mesh",
                        help=f"comma-separated, of {', '.join(CASES)}")
    parser.add_argument("--limit-gib", type=float, help="also run under this RLIMIT_AS")
    args = parser.parse_args()
    for name in args.case.split(","):
        run(name, None)
        if args.limit_gib:
            run(name, args.limit_gib)


if __name__ == "__main__":
    main()
