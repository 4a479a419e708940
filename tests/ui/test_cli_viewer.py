"""`argitasuna LESSON` and `argitasuna SHOT.png` through the command line, each in a process
of its own on a headless window (ARGITASUNA_HEADLESS=1) for a few frames."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]



def test_the_command_line_opens_a_lesson_and_a_screenshot_in_the_viewer(tmp_path):
    """`argitasuna LESSON` and `argitasuna SHOT.png` through app.cli, on a headless window
    for a few frames; a missing file is one line and status 2."""
    env = dict(os.environ, ARGITASUNA_HEADLESS="1", ARGITASUNA_FRAMES="3")
    env.pop("DISPLAY", None)
    run = [sys.executable, "-m", "app"]
    done = subprocess.run([*run, "02"], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    shot = tmp_path / "shot.png"
    rendered = subprocess.run([*run, "render", "02", "-o", str(shot), "--size", "32x32"],
                              cwd=ROOT, env=env, capture_output=True, text=True, timeout=120,
                              check=False)
    assert rendered.returncode == 0, rendered.stderr[-2000:]
    done = subprocess.run([*run, str(shot)], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    done = subprocess.run([*run, str(tmp_path / "nothing.png")], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1
