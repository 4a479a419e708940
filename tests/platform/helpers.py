"""What the platform tests share: whether this machine has EGL, an Xvfb of their own, and
the command line in a process of its own. No conftest: .ci/run's no-EGL pass runs these
with --noconftest beside tests/ui/test_xvfb.py (tests/ui's conftest needs EGL)."""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from app.fixed.binding import egl_loads

ROOT = Path(__file__).resolve().parents[2]
EGL = egl_loads()  # False in .ci/run's second pass (scripts/no_egl.sh hides libEGL)

needs_no_egl = pytest.mark.skipif(
    EGL, reason="libEGL loads here: runs in .ci/run's no-EGL pass (scripts/no_egl.sh)")


@contextlib.contextmanager
def xvfb(*extra: str) -> Iterator[str]:
    """A fresh Xvfb on a display number it picks itself (-displayfd); `extra`: its options
    (`-extension GLX`: an X server without GLX)."""
    exe = shutil.which("Xvfb")
    if exe is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb); .ci/run installs it")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen([exe, "-displayfd", str(write_fd), "-screen", "0", "1920x1080x24",
                             "-noreset", "-nolisten", "tcp", *extra], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        number = f.readline().strip()
    try:
        if not number:
            pytest.fail("Xvfb started but did not say which display it took")
        yield f":{number}"
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def environment(display: str | None, **extra: str) -> dict[str, str]:
    """This process's environment with DISPLAY set (or removed) and PyOpenGL's platform left
    to the program, as a student's shell has it."""
    env = dict(os.environ, **extra)
    env.pop("PYOPENGL_PLATFORM", None)
    env.pop("DISPLAY", None)
    if display:
        env["DISPLAY"] = display
    env.setdefault("XDG_CONFIG_HOME", str(ROOT / ".venv" / "test-config"))
    path = os.pathsep.join(p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p)
    env["PYTHONPATH"] = path
    return env


def run(args: list[str], display: str | None, timeout: float = 180,
        **extra: str) -> subprocess.CompletedProcess:
    """`python -m app ARGS` (or `-c SCRIPT` when args[0] is "-c") in a process of its own."""
    command = [sys.executable, *args] if args[0] in ("-c", "-m") else \
        [sys.executable, "-m", "app", *args]
    return subprocess.run(command, cwd=ROOT, env=environment(display, **extra),
                          capture_output=True, text=True, timeout=timeout, check=False)


def one_line(done: subprocess.CompletedProcess) -> str:
    """The refusal: exit 2, one line on stderr, no traceback."""
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2, (done.returncode, done.stderr[-3000:])
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr[-3000:]
    return lines[0]


def verbose_line(done: subprocess.CompletedProcess, renderer: str) -> str:
    """What `render --verbose` said drew it."""
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr, done.stderr[-3000:]
    head = f"argitasuna: {renderer} renderer: "
    lines = [ln for ln in done.stderr.splitlines() if ln.startswith(head)]
    assert len(lines) == 1, done.stderr
    return lines[0][len(head):]
