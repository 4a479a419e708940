"""Stepping a viewer in a real X window, for the scripts tests/ui/test_xvfb.py runs in a
process of their own (the headless conftest cannot be imported there: it sets pyglet's
headless option). Every step is forced: the window must redraw for the X server to see it."""

from __future__ import annotations

import time


def pump(app, frames: int = 3) -> None:
    for _ in range(frames):
        app.step(force=True)
        time.sleep(0.01)


def wait(app, cond, timeout: float = 20.0) -> bool:
    """Step until `cond()` holds; False if it did not within `timeout` seconds."""
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.step(force=True)
        if cond():
            return True
        time.sleep(0.01)
    return False
