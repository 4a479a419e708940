"""File → Open and the output folder's chooser: the desktop's own dialog where there is one,
else a dialog drawn in the window.

imgui-bundle ships portable-file-dialogs, which on Linux runs zenity, matedialog, qarma or
kdialog and reads the answer from it. Where none of them is installed (tried under Xvfb with
no desktop: its open_file() answers at once, with nothing, as if cancelled) the viewer says
nothing would come and draws its own: the folder's path (typed or walked with Up and the
folder names), its lessons, OBJs and PNGs, Open / Cancel, or "Choose this folder".

    d = FileDialog()
    d.open("file" | "folder", start_folder, tr)    File → Open..., Choose the output folder...
    d.draw(pc) -> ("open", path) | ("output", folder) | None    every frame
    d.showing                                      Esc closes it (the topmost thing)
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from imgui_bundle import imgui
from imgui_bundle import portable_file_dialogs as pfd

from ..state import PanelContext

POPUP = "###file_dialog"
SUFFIXES = (".toml", ".obj", ".png")
HELPERS = ("zenity", "matedialog", "qarma", "kdialog")  # what portable-file-dialogs runs
MAX_ENTRIES = 2000  # a folder's entries listed, at most


def desktop_dialogs() -> bool:
    """Whether portable-file-dialogs has a program to show a dialog with here."""
    return any(shutil.which(h) for h in HELPERS)


def open_folder(folder: Path) -> bool:
    """Show `folder` in the desktop's file manager (xdg-open); False where there is none."""
    exe = shutil.which("xdg-open")
    if exe is None:
        return False
    Path(folder).mkdir(parents=True, exist_ok=True)
    subprocess.Popen([exe, str(folder)], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                     stderr=subprocess.DEVNULL, start_new_session=True)
    return True


def entries(folder: Path) -> tuple[list[Path], list[Path]]:
    """(sub-folders, files the viewer opens) of `folder`, sorted; hidden ones left out."""
    folders, files = [], []
    try:
        for p in sorted(folder.iterdir(), key=lambda p: p.name.lower())[:MAX_ENTRIES]:
            if p.name.startswith("."):
                continue
            if p.is_dir():
                folders.append(p)
            elif p.suffix.lower() in SUFFIXES:
                files.append(p)
    except OSError:
        pass
    return folders, files


def _record(w, wid: str) -> None:
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    w.rects[wid] = (mn.x, mn.y, mx.x, mx.y)  # where tests click


class FileDialog:
    def __init__(self) -> None:
        self.mode: str | None = None  # "file" or "folder" while the window's dialog shows
        self.folder = Path.cwd()
        self.typed = ""  # the folder field
        self.native = None  # a portable-file-dialogs dialog running
        self._open_popup = False
        self.desktop = desktop_dialogs()

    @property
    def showing(self) -> bool:
        return self.mode is not None

    def open(self, mode: str, start: Path, tr) -> None:
        start = Path(start)
        folder = start if start.is_dir() else Path.cwd()
        if self.desktop:
            if mode == "file":
                self.native = ("file", pfd.open_file(tr("dialog_open"), str(folder), [
                    "Argitasuna (.toml .obj .png)", "*.toml *.obj *.png"]))
            else:
                self.native = ("folder", pfd.select_folder(tr("dialog_folder"), str(folder)))
            return
        self.mode, self.folder, self.typed = mode, folder, str(folder)
        self._open_popup = True

    def close(self) -> None:
        self.mode = None

    def draw(self, pc: PanelContext):
        """The dialog's answer this frame, or None."""
        if self.native is not None:  # the desktop's dialog: ask whether it has answered
            kind, d = self.native
            if not d.ready(0):
                return None
            self.native = None
            got = d.result()
            if kind == "file":
                return ("open", got[0]) if got else None
            return ("output", got) if got else None
        if self.mode is None:
            return None
        tr, w = pc.tr, pc.w
        if self._open_popup:
            imgui.open_popup(POPUP)
            self._open_popup = False
        vp = imgui.get_main_viewport()
        imgui.set_next_window_size(imgui.ImVec2(min(720, vp.size.x - 40),
                                                min(520, vp.size.y - 60)), imgui.Cond_.always)
        imgui.set_next_window_pos(imgui.ImVec2(vp.size.x / 2, vp.size.y / 2),
                                  imgui.Cond_.always, imgui.ImVec2(0.5, 0.5))
        title = tr("dialog_open") if self.mode == "file" else tr("dialog_folder")
        answer = None
        opened, _ = imgui.begin_popup_modal(title + POPUP, None,
                                            imgui.WindowFlags_.no_saved_settings)
        if not opened:
            self.mode = None  # closed by imgui (Esc)
            return None
        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        w.rects["dialog.file"] = (pos.x, pos.y, pos.x + size.x, pos.y + size.y)
        if w.button("dialog.up", tr("dialog_up")):
            self._go(self.folder.parent)
        imgui.same_line()
        imgui.set_next_item_width(-1)
        entered, self.typed = imgui.input_text("##dialog.path", self.typed,
                                               imgui.InputTextFlags_.enter_returns_true)
        typed = w.inject.pop("dialog.path", None)
        if typed is not None:
            entered, self.typed = True, str(typed)
        if entered:
            p = Path(self.typed).expanduser()
            if p.is_file() and self.mode == "file":
                answer = ("open", str(p))
            elif p.is_dir():
                self._go(p)
            else:
                pc.w.values["dialog.problem"] = tr("dialog_no_folder", path=self.typed)
        folders, files = entries(self.folder)
        foot = imgui.get_frame_height_with_spacing() * 1.5
        if imgui.begin_child("dialog.list", imgui.ImVec2(0, -foot)):
            for k, p in enumerate(folders):
                if imgui.selectable(f"[{p.name}]##dir{k}", False)[0]:
                    self._go(p)
                _record(w, f"dialog.dir.{p.name}")
            for k, p in enumerate(files if self.mode == "file" else []):
                if imgui.selectable(f"{p.name}##file{k}", False)[0]:
                    answer = ("open", str(p))
                _record(w, f"dialog.file.{p.name}")
            if not folders and not files and self.mode == "file":
                imgui.text_disabled(tr("dialog_empty"))
        imgui.end_child()
        w.values["dialog.files"] = [p.name for p in files]
        w.values["dialog.folder"] = str(self.folder)
        if self.mode == "folder":
            if w.button("dialog.choose", tr("dialog_choose")):
                answer = ("output", str(self.folder))
            imgui.same_line()
        if w.button("dialog.cancel", tr("dialog_cancel")):
            self.mode = None
        if answer is not None:
            self.mode = None
        if self.mode is None:
            imgui.close_current_popup()
        imgui.end_popup()
        return answer

    def _go(self, folder: Path) -> None:
        self.folder = folder
        self.typed = str(folder)
