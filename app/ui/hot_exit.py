"""Hot exit: the session (every lesson's edited Scene with its undo and redo, the lesson on
screen) in a file of the config directory, written while the viewer runs and when it ends by
any path, and read back when it starts again. Nothing a lecturer or student made is lost to
a Ctrl+Q, a closed window, a logout's SIGTERM or a crash (at most the last WRITE_EVERY).

    store = SessionFile(session_path())
    notes = store.restore(session, keep_lesson)   at start: the edits back, and a notice
    store.maybe_write(session)                    every frame: debounced, off the UI thread
    store.write_now(session)                      on exit, and before the process ends

The file is gzip-compressed JSON: per lesson, its Scenes as the lesson files write them
(`scene_to_dict`, read back through the same validating `parse_scene`) and the indices of
the current one, the undo and the redo steps; at most SAVED_STEPS of each are kept (the
viewer keeps edits.MAX_STEPS in memory), so the file stays bounded whatever the session's
length. Every write is atomic (app/core/output.py: a temporary file renamed over the old
one), so a kill at any moment leaves the last complete file. A file that does not read is
kept as `<name>.broken` and the viewer starts without it, saying so in one line.
"""

from __future__ import annotations

import concurrent.futures
import gzip
import io
import json
import time
from datetime import datetime
from pathlib import Path

from ..core.lesson import LessonError, parse_scene
from ..core.output import atomic_write
from ..core.scene_io import scene_to_dict
from .config import config_path
from .edits import History
from .session import LessonSession, note

FORMAT = "argitasuna-session"
VERSION = 1
SAVED_STEPS = 20  # undo (and redo) steps kept in the file, per lesson: reading a
# Scene back (validated) takes ~0.7 ms, and 18 lessons x 41 Scenes is 0.5 s at start
WRITE_EVERY = 0.5  # seconds: at most this often, so a crash loses at most this much
MAX_BYTES = 64 << 20  # the file inflated: refused beyond (a session is well under 1 MB)


def session_path() -> Path:
    return config_path().with_name("session.json.gz")


class SessionError(ValueError):
    pass


def _scenes_of(h: History) -> tuple[list, list, list]:
    undo, redo = h.undo_stack[-SAVED_STEPS:], h.redo_stack[-SAVED_STEPS:]
    return [h.current, *undo, *redo], undo, redo


def session_data(session: LessonSession, cache: dict | None = None) -> dict:
    """The session as plain data. `cache` (id -> (scene, dict)) spares converting the Scenes
    written last time again: they are immutable, and most of them did not change."""
    cache = {} if cache is None else cache
    lessons = []
    for path, h in session.edits.items():
        if path is None:
            continue  # a scene opened from a screenshot alone: its file still has it
        if not h.undo_stack and not h.redo_stack:
            continue  # never edited (an edit is always a step to undo)
        scenes, undo, redo = _scenes_of(h)
        dicts = []
        for s in scenes:
            hit = cache.get(id(s))
            if hit is None or hit[0] is not s:
                hit = cache[id(s)] = (s, scene_to_dict(s))
            dicts.append(hit[1])
        lessons.append({"path": str(path), "scenes": dicts,
                        "undo": list(range(1, 1 + len(undo))),
                        "redo": list(range(1 + len(undo), 1 + len(undo) + len(redo)))})
    on_screen = session.lesson.path if session.lesson is not None else None
    return {"format": FORMAT, "version": VERSION,
            "saved_at": datetime.now().isoformat(timespec="seconds"),
            "on_screen": str(on_screen) if on_screen is not None else None,
            "lessons": lessons}


def encode(data: dict) -> bytes:
    return gzip.compress(json.dumps(data, separators=(",", ":")).encode("utf-8"), 6)


def decode(raw: bytes, where: str) -> dict:
    """The session data in `raw`, checked: a SessionError says what is wrong."""
    try:
        with gzip.GzipFile(fileobj=io.BytesIO(raw)) as f:
            text = f.read(MAX_BYTES + 1)
    except (OSError, EOFError) as e:
        raise SessionError(f"{where}: not a session file ({e})") from None
    if len(text) > MAX_BYTES:
        raise SessionError(f"{where}: over {MAX_BYTES >> 20} MB inflated")
    try:
        data = json.loads(text.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as e:
        raise SessionError(f"{where}: not JSON ({e})") from None
    if not (isinstance(data, dict) and data.get("format") == FORMAT):
        raise SessionError(f"{where}: not an Argitasuna session file")
    if data.get("version") != VERSION:
        raise SessionError(f"{where}: version {data.get('version')!r} (this viewer reads "
                           f"{VERSION})")
    if not isinstance(data.get("lessons"), list):
        raise SessionError(f"{where}: lessons = {data.get('lessons')!r}: a list is needed")
    return data


def _history(entry, where: str) -> tuple[Path, History]:
    """A lesson's path and History from its entry (LessonError, SessionError, KeyError...)."""
    scenes = [parse_scene(d, f"{where} ({entry['path']})") for d in entry["scenes"]]
    h = History(scenes[0])
    h.undo_stack = [scenes[i] for i in entry["undo"]]
    h.redo_stack = [scenes[i] for i in entry["redo"]]
    return Path(entry["path"]), h


class SessionFile:
    def __init__(self, path: Path):
        self.path = Path(path)
        self._writer = concurrent.futures.ThreadPoolExecutor(
            1, thread_name_prefix="argitasuna-session")
        self._pending: concurrent.futures.Future | None = None
        self._written_key: tuple | None = None
        self._written_at = 0.0
        self._cache: dict = {}
        self.writes = 0  # files written (the soak counts them)
        self.problem: str | None = None  # the last write that failed, said once

    # --- reading ------------------------------------------------------------------------

    def restore(self, session: LessonSession, keep_lesson: bool) -> list:
        """Put the saved edits into `session` (the lesson on screen too, unless
        `keep_lesson`: the command line named one). The notes to show: the notice that
        the edits are back, or why the file was set aside."""
        try:
            raw = self.path.read_bytes()
        except FileNotFoundError:
            return []
        except OSError as e:
            return [note("session_unreadable", path=str(self.path), error=e.strerror or str(e))]
        try:
            data = decode(raw, str(self.path))
            restored = [_history(e, str(self.path)) for e in data["lessons"]]
        except (SessionError, LessonError, KeyError, IndexError, TypeError, ValueError) as e:
            broken = self.path.with_name(self.path.name + ".broken")
            try:
                self.path.replace(broken)
            except OSError:
                broken = self.path
            first = str(e).splitlines()[0] if str(e) else type(e).__name__
            return [note("session_broken", error=first, path=str(broken))]
        if not restored:
            return []
        session.track(False)
        for path, h in restored:
            session.edits.put(path, h)
            if session.deck.find(path) is None and path.is_file():
                session.deck.add(path)  # a lesson opened from elsewhere: back in the deck
        on_screen = data.get("on_screen")
        index = session.deck.find(Path(on_screen)) if isinstance(on_screen, str) else None
        if keep_lesson or index is None:
            if session.lesson is not None:
                session.scene = session.edits.scene_for(session.lesson.path,
                                                        session.lesson.scene)
        else:
            session.goto(index)
        self._written_key = self._key(session)
        when = str(data.get("saved_at", "?")).replace("T", " ")
        return [note("session_back", time=when)]

    # --- writing ------------------------------------------------------------------------

    @staticmethod
    def _key(session: LessonSession) -> tuple:
        """Changes whenever something the file holds does (cheap: a few ids a lesson)."""
        return (session.key, tuple((p, id(h.current), len(h.undo_stack), len(h.redo_stack))
                                   for p, h in session.edits.items()))

    def maybe_write(self, session: LessonSession, now: float | None = None) -> bool:
        """Write the session if it changed, at most every WRITE_EVERY seconds and never
        two writes at once; True when a write was started."""
        now = time.monotonic() if now is None else now
        if now - self._written_at < WRITE_EVERY:
            return False
        if self._pending is not None and not self._pending.done():
            return False
        key = self._key(session)
        if key == self._written_key:
            return False
        data = session_data(session, self._cache)
        self._prune(session)
        self._written_key, self._written_at = key, now
        self._pending = self._writer.submit(self._write, data)
        return True

    def write_now(self, session: LessonSession) -> None:
        """On exit: the session as it is, written before this returns."""
        if self._pending is not None:
            self._pending.result()
        session.track(False)
        if self._key(session) != self._written_key:
            self._write(session_data(session, self._cache))
            self._written_key = self._key(session)

    def _write(self, data: dict) -> None:
        blob = encode(data)
        try:
            atomic_write(self.path, lambda fh: fh.write(blob))
            self.writes += 1
            self.problem = None
        except OSError as e:
            self.problem = str(e)

    def _prune(self, session: LessonSession) -> None:
        live = {id(s) for _, h in session.edits.items() for s in _scenes_of(h)[0]}
        for k in [k for k in self._cache if k not in live]:
            del self._cache[k]

    def close(self) -> None:
        self._writer.shutdown(wait=True)
