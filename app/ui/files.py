"""What the viewer writes: screenshots of the window or of one view (a PNG with the Scene
in it, app/ui/screenshot.py), on a writer thread so a frame never waits for the disk.

    files = Files()
    files.screenshot(scene, lesson, ui, views, "gpu", (1920, 1080))   a Future of the path
    files.read_window(ctx, fb_size, ui)     at the end of a frame, when a window shot waits
    files.messages                          what to say in the status line (from any thread)
"""

from __future__ import annotations

import collections
import concurrent.futures
import os
from pathlib import Path

from ..core.frame import rows_from_gl
from ..core.model import Scene
from ..core.scene_io import dumps_toml, scene_to_dict
from ..cpu.pipeline import CpuRenderer
from . import screenshot as shot
from .state import tr
from .views import diff_heatmap


class Files:
    def __init__(self) -> None:
        self.writer = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="argitasuna-png")
        self.last_shot: concurrent.futures.Future | None = None
        self.window_pending: concurrent.futures.Future | None = None
        self._window_write = None
        self.messages: collections.deque = collections.deque()

    def screenshot(self, scene: Scene, lesson, ui, views, target: str | None = None,
                   size: tuple[int, int] | None = None) -> concurrent.futures.Future:
        """Export the window (read back at the end of this frame) or one view rendered at
        `size` (default: ui.shot_size) to a new numbered PNG with the Scene embedded. The
        future gives the path; `messages` gets where it went."""
        target = target or ui.shot_target
        size = tuple(size or ui.shot_size)
        lesson_path = lesson.path if lesson is not None else None
        text = shot.metadata(scene, target, lesson_path)
        problem = shot.reload_problem(text)
        folder = ui.shot_dir
        base = lesson.slug if lesson is not None else "argitasuna"
        stem = shot.slug(f"{base}-{target}")
        lang = ui.lang

        def write(rgba8):
            return shot.save(folder, stem, rgba8, text)

        if target == "window":
            future: concurrent.futures.Future = concurrent.futures.Future()
            self.window_pending = future
            self._window_write = write
        elif target == "gpu":
            frame = views.gpu_frame(scene, size)
            future = self.writer.submit(write, frame.rgba8)
        elif target == "cpu":
            future = self.writer.submit(lambda: write(_cpu_render(scene, size).rgba8))
        elif target == "diff":
            gpu_rgba = views.gpu_frame(scene, size).rgba8

            def diff_job():
                return write(diff_heatmap(gpu_rgba, _cpu_render(scene, size).rgba8).rgba8)

            future = self.writer.submit(diff_job)
        elif target == "fixed":
            if views.fixed is None:
                raise ValueError("the fixed renderer is off")
            rendered = views.fixed.worker.submit(lambda r: r.render(scene, size))
            future = concurrent.futures.Future()

            def after_fixed(f):
                try:
                    future.set_result(write(f.result().rgba8))
                except BaseException as e:  # noqa: BLE001
                    future.set_exception(e)

            rendered.add_done_callback(after_fixed)
        else:
            raise ValueError(f"unknown screenshot target {target!r}")
        future.add_done_callback(lambda f: self._done(f, lang, problem))
        self.last_shot = future
        return future

    def read_window(self, ctx, fb_size: tuple[int, int]) -> None:
        """The window as drawn this frame, written on the writer thread."""
        future, write = self.window_pending, self._window_write
        self.window_pending = self._window_write = None
        fb_w, fb_h = fb_size
        data = ctx.screen.read(viewport=(0, 0, fb_w, fb_h), components=4, alignment=1)
        _ = ctx.error  # reading the default framebuffer may leave an error flag behind
        rgba = rows_from_gl(data, fb_w, fb_h)
        rgba[..., 3] = 255

        def job():
            try:
                future.set_result(write(rgba))
            except BaseException as e:  # noqa: BLE001
                future.set_exception(e)

        self.writer.submit(job)

    def _done(self, future: concurrent.futures.Future, lang: str,
              problem: str | None = None) -> None:
        try:
            path = future.result()
            message = tr("saved_to", lang, path=str(path))
            if problem:
                message += " — " + tr("shot_no_reload", lang, reason=problem)
            self.messages.append(message)
        except BaseException as e:  # noqa: BLE001
            self.messages.append(tr("save_failed", lang, error=str(e)))

    def close(self) -> None:
        self.writer.shutdown(wait=True)


# --- the edited scene as a lesson file -------------------------------------------------------

MODIFIED_NOTE = {"eu": "*Ikasgai honen bertsio aldatua, ikustailean gordea.*",
                 "en": "*A modified version of this lesson, saved from the viewer.*"}


LEFT_OUT = {"eu": "*Kopia honek ez ditu {name} ikasgaiaren {what}: ireki hura haientzat.*",
            "en": "*This copy leaves out the {what} of the lesson {name}: open that lesson "
                  "for them.*"}
PARTS = {"eu": ("irudiak ({n} aldaera)", "ariketak", " eta "),
         "en": ("pictures ({n} variants)", "exercises", " and ")}


def left_out(lesson, lang: str) -> str:
    """The sentence that says which parts of `lesson` a saved copy does not carry (its
    variants, the pictures its text speaks of, and its exercises): "" when none."""
    pictures, exercise, joint = PARTS[lang]
    parts = []
    if lesson.variants:
        parts.append(pictures.format(n=len(lesson.variants)))
    if lesson.exercises:
        parts.append(exercise)
    if not parts:
        return ""
    return LEFT_OUT[lang].format(name=lesson.path.name, what=joint.join(parts))


def lesson_toml(scene: Scene, lesson) -> str:
    """A lesson file of `scene`: the lesson's title and text kept, with a "modified" note
    that says what the copy leaves out (the variants and the exercise belong to the
    original scene: the note names the original file, where they are), its formula
    overlays, panels and size."""
    meta: dict = {}
    if lesson is not None:
        notes = {lang: "\n\n".join(filter(None, (MODIFIED_NOTE[lang], left_out(lesson, lang))))
                 for lang in ("eu", "en")}
        meta["title"] = f"{lesson.title} (aldatua)"
        meta["title_en"] = f"{lesson.title_en or lesson.title} (modified)"
        meta["text"] = notes["eu"] + "\n\n" + lesson.text
        meta["text_en"] = notes["en"] + "\n\n" + (lesson.text_en or lesson.text)
        meta["formula"] = list(lesson.formula)
        meta["panels"] = list(lesson.panels)
        meta["size"] = [int(v) for v in lesson.size]
    else:
        meta["title"] = "Argitasuna"
        meta["text"] = MODIFIED_NOTE["eu"]
        meta["text_en"] = MODIFIED_NOTE["en"]
    source = f" from {lesson.path.name}" if lesson is not None else ""
    return f"# Argitasuna lesson, saved by the viewer{source}\n" + dumps_toml(
        {"lesson": meta, **scene_to_dict(scene)})


def write_new(folder: Path, stem: str, suffix: str, text: str) -> Path:
    """`text` in the first free `<stem>-NNN<suffix>` of `folder`, atomically (a temporary
    file linked to its name: a file that exists, or appears meanwhile, is never
    replaced)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / f".{stem}.{os.getpid()}.tmp"
    tmp.write_text(text, encoding="utf-8")
    try:
        for n in range(1, 10000):
            path = folder / f"{stem}-{n:03d}{suffix}"
            try:
                os.link(tmp, path)
                return path
            except FileExistsError:
                continue
        raise FileExistsError(f"{folder}: no free name for {stem}-NNN{suffix}")
    finally:
        tmp.unlink(missing_ok=True)


def save_lesson(scene: Scene, lesson, folder: Path) -> Path:
    """Ctrl+S: the edited scene as a new lesson file in `folder`; never over another."""
    base = lesson.slug if lesson is not None else "argitasuna"
    return write_new(folder, shot.slug(f"{base}-aldatua"), ".toml", lesson_toml(scene, lesson))


def _cpu_render(scene: Scene, size):
    return CpuRenderer().render(scene, tuple(size))
