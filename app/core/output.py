"""Files the program writes: checked before the work, written whole or not at all.

    check_output("out/x.png")            # before rendering: can a file be made there?
    check_output("report", folder=True)   # a folder of results
    atomic_write(path, lambda fh: ..., overwrite=False)

`atomic_write` writes a hidden temporary file next to `path` and renames it into place,
so a reader never sees half a file. The file gets the mode any new file gets (0666 less
the umask), not mkstemp's private 0600. SIGINT (KeyboardInterrupt) and, when writing from
the main thread, SIGTERM remove the temporary file before the program ends. Every failure
is an OutputError naming the user's path, not the temporary file, in one line.
"""

from __future__ import annotations

import os
import signal
import tempfile
import threading
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO


class OutputError(OSError):
    """An output that cannot be written: one line naming the user's path (an OSError, so
    callers that catch OSError still do)."""


def _reason(e: OSError) -> str:
    return (e.strerror or str(e)).lower()


def _nearest_existing(p: Path) -> Path:
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def check_output(path: str | Path, folder: bool = False, overwrite: bool = True) -> Path:
    """Refuse, before any work, an output that cannot be written: `path` is the file to be
    written (or, with folder=True, the folder to fill). Missing folders are fine (writing
    creates them) if the nearest existing one takes new files; nothing is created here."""
    path = Path(path)
    shown = str(path)
    if folder:
        if path.exists() and not path.is_dir():
            raise OutputError(f"{shown}: exists and is not a folder")
        holder = path
    else:
        if path.is_dir():
            raise OutputError(f"{shown}: is a folder, not a file name")
        if path.exists() and not overwrite:
            raise OutputError(f"{shown} exists; not overwriting it (use --force)")
        holder = path.parent
    base = _nearest_existing(Path(os.path.abspath(holder)))
    if not base.is_dir():
        raise OutputError(f"{shown}: cannot be written: {base} is a file, not a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=".argitasuna-probe.", dir=base)
    except OSError as e:
        raise OutputError(f"{shown}: cannot be written: no new file can be made in {base} "
                          f"({_reason(e)})") from None
    os.close(fd)
    os.unlink(probe)
    return path


def _umask() -> int:
    """The process's umask, read without changing it (os.umask sets it, which races with
    other threads creating files)."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _on_sigterm(signum, frame):  # noqa: ARG001
    raise SystemExit(128 + signum)  # unwinds through atomic_write, which removes its file


def atomic_write(path: str | Path, write: Callable[[BinaryIO], None],
                 overwrite: bool = True) -> Path:
    """Call `write(fh)` on a temporary file beside `path`, then rename it to `path`
    (creating missing folders). overwrite=False: an existing `path` is a FileExistsError,
    also when another writer takes the name meanwhile."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; not overwriting it")
    # SIGTERM becomes SystemExit before the temporary file exists, so no moment has a file
    # that the signal would leave behind (signal handlers can be set in the main thread only)
    main = threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGTERM, _on_sigterm) if main else None
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        if hasattr(os, "fchmod"):  # POSIX: the mode any new file gets, not 0600
            os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        if overwrite:
            os.replace(tmp, path)
        else:
            os.link(tmp, path)  # fails if the name was taken meanwhile
            os.unlink(tmp)
    except BaseException as e:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(e, OSError) and not isinstance(e, FileExistsError | OutputError):
            raise OutputError(f"{path}: cannot be written: {_reason(e)}") from None
        raise
    finally:
        if main:
            signal.signal(signal.SIGTERM, signal.SIG_DFL if old is None else old)
    return path


def atomic_write_text(path: str | Path, text: str, overwrite: bool = True) -> Path:
    """`atomic_write` of a UTF-8 text (a report's Markdown or CSV)."""
    return atomic_write(path, lambda fh: fh.write(text.encode("utf-8")), overwrite)
