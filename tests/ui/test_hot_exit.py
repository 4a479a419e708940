"""Hot exit (issue 21): the session file keeps every lesson's edits and undo, is read back on
the next start, is set aside when broken, stays bounded over thousands of edits and is
never half written (kill -9 at any moment leaves the last good one); SIGTERM and SIGHUP end
the viewer as Ctrl+Q does (the settings and the session written, exit 0), and a broken
config survives as viewer.toml.broken. The session logic runs without a window; the viewer
itself in processes of its own (ARGITASUNA_HEADLESS=1)."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import textwrap
import time
from dataclasses import replace
from pathlib import Path

from app.core.scene_io import canonical_scene
from app.ui import config as cfg
from app.ui import hot_exit
from app.ui.hot_exit import SessionFile, decode
from app.ui.session import LessonSession
from app.ui.state import LESSONS_DIR, LessonDeck

ROOT = Path(__file__).resolve().parents[2]
L11 = LESSONS_DIR / "11-argi-fokua.toml"


def _session() -> LessonSession:
    s = LessonSession(LessonDeck.from_dir(LESSONS_DIR))
    s.open_target(None)
    return s


def _edit(s: LessonSession, k: int) -> None:
    light = s.scene.lights[0]
    s.scene = replace(s.scene, lights=(replace(light, diffuse=(0.1 + (k % 80) / 100, 0.5,
                                                               0.5, 1.0)), *s.scene.lights[1:]))
    s.track(False)


def test_the_session_comes_back_with_its_undo_and_the_lesson_on_screen(tmp_path):
    s = _session()
    store = SessionFile(tmp_path / "session.json.gz")
    s.goto(s.deck.find(L11))
    s.variant(2)
    s.track(False)
    variant = s.scene
    s.goto(3)
    _edit(s, 1)
    _edit(s, 2)
    edited3 = s.scene
    s.goto(s.deck.find(L11))  # the lesson on screen
    store.write_now(s)
    store.close()
    back = _session()
    store = SessionFile(tmp_path / "session.json.gz")
    notes = store.restore(back, keep_lesson=False)
    assert [k for k, _ in notes] == ["session_back"]
    assert back.lesson.path == L11.resolve() and back.scene == canonical_scene(variant)
    back.undo()
    assert back.scene == back.lesson.scene  # the variant was one undoable step
    back.goto(3)
    assert back.scene == canonical_scene(edited3)
    back.undo()
    back.undo()
    assert back.scene == back.lesson.scene
    store.close()
    # a target named on the command line wins, with its own edits
    other = _session()
    SessionFile(tmp_path / "session.json.gz").restore(other, keep_lesson=True)
    assert other.lesson.path == other.deck.paths[0].resolve()


def test_a_broken_session_file_is_set_aside_and_said_in_one_line(tmp_path):
    path = tmp_path / "session.json.gz"
    for raw in (b"not gzip", hot_exit.encode({"format": "other"}),
                hot_exit.encode({"format": hot_exit.FORMAT, "version": 1, "lessons": [
                    {"path": str(L11), "scenes": [{"lights": "x"}], "undo": [], "redo": []}]})):
        path.write_bytes(raw)
        s = _session()
        notes = SessionFile(path).restore(s, keep_lesson=False)
        assert [k for k, _ in notes] == ["session_broken"], notes
        assert "\n" not in notes[0][1]["error"]
        assert not path.exists() and (tmp_path / "session.json.gz.broken").read_bytes() == raw
        assert s.scene == s.lesson.scene  # started without it
        (tmp_path / "session.json.gz.broken").unlink()


SOAK = textwrap.dedent(r"""
    import sys, time
    from dataclasses import replace
    from app.ui.hot_exit import SessionFile
    from app.ui.session import LessonSession
    from app.ui.state import LESSONS_DIR, LessonDeck

    s = LessonSession(LessonDeck.from_dir(LESSONS_DIR))
    s.open_target(None)
    store = SessionFile(sys.argv[1])
    n, edits = 0, int(sys.argv[2])
    t = 0.0
    while n < edits:
        n += 1
        if n % 400 == 0:
            s.goto((n // 400) % len(s.deck))
        light = s.scene.lights[0]
        g = (n % 97) / 100
        s.scene = replace(s.scene, lights=(replace(light, diffuse=(g, 0.5, 0.5, 1.0)),
                                           *s.scene.lights[1:]))
        s.track(False)
        t += 0.05  # 20 edits a second of the session's own clock
        store.maybe_write(s, now=t)
        time.sleep(0.001)  # a frame's worth of other work, as in the viewer
    store.write_now(s)
    print(store.writes, n, flush=True)
    if len(sys.argv) > 3:
        time.sleep(60)  # killed here, or before
""")


def test_soak_5000_edits_bounded_file_and_kill_9_leaves_the_last_good_session(tmp_path):
    path = tmp_path / "session.json.gz"
    done = subprocess.run([sys.executable, "-c", SOAK, str(path), "5000"], cwd=ROOT,
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    writes, edits = map(int, done.stdout.split())
    # written along the way (at most every WRITE_EVERY of the session's clock), not only at
    # the end
    assert edits == 5000 and writes >= 100, done.stdout
    size = path.stat().st_size
    data = decode(path.read_bytes(), str(path))
    steps = max(len(e["undo"]) for e in data["lessons"])
    assert steps <= hot_exit.SAVED_STEPS
    assert size < 1 << 20, size  # bounded: SAVED_STEPS scenes per lesson, compressed
    s = _session()
    assert [k for k, _ in SessionFile(path).restore(s, keep_lesson=False)] == ["session_back"]
    # kill -9 at random moments while it writes: the file is always a whole session
    rng = random.Random(21)
    for _ in range(4):
        proc = subprocess.Popen([sys.executable, "-c", SOAK, str(path), "100000", "wait"],
                                cwd=ROOT, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(1.5, 4.0))
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        decode(path.read_bytes(), str(path))  # complete, never a torn write
        s = _session()
        notes = SessionFile(path).restore(s, keep_lesson=False)
        assert [k for k, _ in notes] == ["session_back"], notes


def _viewer(tmp_path, *args, env=None, frames=None):
    home = tmp_path / "config"
    e = dict(os.environ, XDG_CONFIG_HOME=str(home), ARGITASUNA_HEADLESS="1", **(env or {}))
    e.pop("ARGITASUNA_FRAMES", None)
    if frames is not None:
        e["ARGITASUNA_FRAMES"] = str(frames)
    return subprocess.Popen([sys.executable, "-m", "app", *args], cwd=tmp_path, env=e,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True), home


def test_sigterm_and_sighup_end_the_viewer_as_ctrl_q_does(tmp_path):
    """D2 of issue 21: SIGTERM ended the viewer with 143 and wrote no viewer.toml."""
    for sig in (signal.SIGTERM, signal.SIGHUP):
        proc, home = _viewer(tmp_path, "--lang", "en", "11")
        time.sleep(8)  # started and drawing
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=60)
        assert proc.returncode == 0, (sig, proc.returncode, err[-2000:])
        saved, problem = cfg.load(home / "argitasuna" / "viewer.toml")
        assert problem is None and saved.lang == "en", err
        assert (home / "argitasuna" / "session.json.gz").exists()
        assert "Traceback" not in err
        (home / "argitasuna" / "viewer.toml").unlink()


def test_a_broken_config_survives_as_viewer_toml_broken(tmp_path):
    """D3 of issue 21: a config with one typo was replaced by the defaults on exit, its
    recent files gone, no copy kept."""
    conf = tmp_path / "config" / "argitasuna" / "viewer.toml"
    conf.parent.mkdir(parents=True)
    text = 'lang = "fr"\nrecent = ["/home/irakaslea/ikasgaia.toml"]\n'
    conf.write_text(text, encoding="utf-8")
    proc, _ = _viewer(tmp_path, frames=3)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err[-2000:]
    lines = [x for x in err.splitlines() if "viewer.toml" in x]
    assert len(lines) == 1 and "'fr'" in lines[0] and "viewer.toml.broken" in lines[0], err
    assert (conf.parent / "viewer.toml.broken").read_text(encoding="utf-8") == text
    assert cfg.load(conf)[1] is None  # and a good one written on exit
