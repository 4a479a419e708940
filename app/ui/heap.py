"""Giving the heap's free memory back to the system now and then (glibc's malloc_trim).

Why: over a long session of edits the viewer's resident memory crept up (benchmarks/
soak_viewer.py, headless, 10 000 frames: +16 %) although nothing it keeps grows (Python's own
allocations stay flat, imgui's textures too): the cpu reference, the coarse orbit view and
the exercise run on threads, each with a malloc arena of its own, and what their numpy
temporaries free stays in those arenas. `malloc_trim(0)` hands free pages back (the same run
with it: flat from frame 3 000 on). It is called at most every EVERY_SECONDS and not while a
widget is held (a slider drag must not wait for its few milliseconds). Elsewhere than glibc
it does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import time


class HeapTrimmer:
    EVERY_SECONDS = 5.0

    def __init__(self) -> None:
        self._trim = None
        try:
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
            self._trim = libc.malloc_trim
            self._trim.argtypes = [ctypes.c_size_t]
            self._trim.restype = ctypes.c_int
        except (OSError, AttributeError):  # not glibc: nothing to do
            self._trim = None
        self._last = time.perf_counter()
        self.seconds: list[float] = []  # how long each trim took (the soak prints them)

    def now(self) -> None:
        """Trim now (benchmarks/soak_viewer.py, to read what is kept between two trims)."""
        if self._trim is not None:
            self._trim(0)
            self._last = time.perf_counter()

    def maybe(self, busy: bool) -> None:
        """Trim if it is due and the user is not holding a widget (`busy`)."""
        if self._trim is None or busy:
            return
        start = time.perf_counter()
        if start - self._last < self.EVERY_SECONDS:
            return
        self.now()
        self.seconds.append(self._last - start)
        del self.seconds[:-100]


__all__ = ["HeapTrimmer"]
