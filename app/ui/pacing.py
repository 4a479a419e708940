"""Which frames the viewer draws. On llvmpipe a redraw costs milliseconds of the two cores
the cpu reference needs, so a frame in which nothing can have changed (no input, no finished
render, the same Scene and UI state) is skipped; after an input event a few frames are drawn
(imgui settles hover, active and release states over a couple of frames), and one at least
every MAX_IDLE_SECONDS whatever happens.

    pacer.event()                     an input event: draw the next frames
    pacer.needs(state, urgent)        draw this frame?
    pacer.drawn(before, after)        a frame was drawn; the state it began and ended with
"""

from __future__ import annotations

import time


class FramePacer:
    FRAMES_AFTER_EVENT = 3
    MAX_IDLE_SECONDS = 0.5  # redraw at least this often, whatever happens

    def __init__(self) -> None:
        self.dirty = self.FRAMES_AFTER_EVENT  # frames still to draw
        self.drawn_state: tuple | None = None
        self.drawn_at = 0.0
        self.skipped = 0  # frames skipped so far

    def event(self, *args) -> None:
        self.dirty = self.FRAMES_AFTER_EVENT

    def wake(self) -> None:
        """Something new to show (a finished render): one frame."""
        self.dirty = max(self.dirty, 1)

    def needs(self, state: tuple, urgent: bool = False) -> bool:
        if self.dirty > 0 or urgent:
            return True
        if time.perf_counter() - self.drawn_at > self.MAX_IDLE_SECONDS:
            return True
        if state != self.drawn_state:
            return True
        self.skipped += 1
        return False

    def drawn(self, before: tuple, after: tuple) -> None:
        self.dirty = max(self.dirty - 1, 0)
        if after != before:  # the GUI changed something: show it in one more frame
            self.dirty = max(self.dirty, 1)
        self.drawn_state = after
        self.drawn_at = time.perf_counter()
