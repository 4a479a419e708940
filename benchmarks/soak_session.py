"""Soak of the session file (hot exit, app/ui/hot_exit.py): N edits over every lesson, the
file written as the viewer writes it (at most every WRITE_EVERY of a simulated clock, 20
edits a second), then the size it settles at, the largest it was, the writes and their cost
on the UI thread (the Scenes to plain data) and on the writer thread (JSON, gzip, the atomic
rename), and the time to read it back.

    .venv/bin/python benchmarks/soak_session.py [--edits 5000]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from app.ui import hot_exit
from app.ui.hot_exit import SessionFile
from app.ui.session import LessonSession
from app.ui.state import LESSONS_DIR, LessonDeck


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--edits", type=int, default=5000)
    args = parser.parse_args()
    s = LessonSession(LessonDeck.from_dir(LESSONS_DIR))
    s.open_target(None)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "session.json.gz"
        store = SessionFile(path)
        clock, ui_seconds, largest = 0.0, [], 0
        for n in range(1, args.edits + 1):
            if n % 250 == 0:
                s.goto((n // 250) % len(s.deck))
            light = s.scene.lights[0]
            s.scene = replace(s.scene, lights=(replace(light, diffuse=((n % 97) / 100, 0.5,
                                                                       0.5, 1.0)),
                                               *s.scene.lights[1:]))
            s.track(False)
            clock += 0.05
            t0 = time.perf_counter()
            if store.maybe_write(s, now=clock):
                ui_seconds.append(time.perf_counter() - t0)
                store._pending.result()  # (measured apart: the writer thread's share)
                largest = max(largest, path.stat().st_size)
        t0 = time.perf_counter()
        store.write_now(s)
        write_seconds = time.perf_counter() - t0
        size = path.stat().st_size
        t0 = time.perf_counter()
        back = LessonSession(LessonDeck.from_dir(LESSONS_DIR))
        back.open_target(None)
        notes = SessionFile(path).restore(back, keep_lesson=False)
        read_seconds = time.perf_counter() - t0
        edited = sum(1 for _, h in back.edits.items() if h.undo_stack)
        store.close()
    ui_seconds.sort()
    print(f"edits {args.edits}, writes {store.writes}, lessons edited {edited}, "
          f"SAVED_STEPS {hot_exit.SAVED_STEPS}")
    print(f"file {size / 1024:.1f} KiB at the end, largest {largest / 1024:.1f} KiB")
    print(f"UI thread per write: median {ui_seconds[len(ui_seconds) // 2] * 1000:.2f} ms, "
          f"max {ui_seconds[-1] * 1000:.2f} ms; a whole write (exit) {write_seconds * 1000:.1f}"
          f" ms; read back {read_seconds * 1000:.0f} ms ({notes[0][0]})")


if __name__ == "__main__":
    main()
