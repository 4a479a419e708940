"""Files the program writes: checked before the work, written whole or not at all.

    check_output("out/x.png")            # before rendering: can a file be made there?
    check_output("report", folder=True)   # a folder of results
    atomic_write(path, lambda fh: ..., overwrite=False)
    shown(path)                          # a path as a message prints it

`check_output` refuses what would fail later: a name longer than the file system takes
(NAME_MAX bytes a component, PATH_MAX in all), a folder where a file goes, a file kept
without --force (a dangling symbolic link is a file the user made), a folder that takes no
new file. `atomic_write` writes a hidden temporary file next to `path` and renames it into
place, so a reader never sees half a file. The temporary name is `.NAME.XXXXXXXX.tmp`
with NAME cut to fit: it is never longer than NAME_MAX when `path`'s own name is not, so a
legal name never fails for the temporary one. The file gets the mode any new file gets
(0666 less the umask), not mkstemp's private 0600. SIGINT (KeyboardInterrupt) and, when
writing from the main thread, SIGTERM remove the temporary file before the program ends.
Every failure is an OutputError (or, for a file kept, a FileExistsError) naming the user's
path, never the temporary file, in one line; names that are not UTF-8 (a Latin-1 byte)
are shown with U+FFFD.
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


NAME_MAX = 255  # bytes in one file name where the file system does not say (Linux, macOS)
PATH_MAX = 4096  # bytes in a whole path (Linux)
_TEMP_EXTRA = len(".") + len(".") + 8 + len(".tmp")  # mkstemp's 8 random characters


def readable(text: str) -> str:
    """`text` with what is not UTF-8 (a file name's Latin-1 byte, which Python keeps as a
    lone surrogate) as U+FFFD: printable on any terminal, never a UnicodeEncodeError."""
    try:
        raw = text.encode("utf-8", "surrogateescape")  # the bytes the name has
    except UnicodeEncodeError:  # a lone surrogate that no byte made
        raw = text.encode("utf-8", "replace")
    return raw.decode("utf-8", "replace")


def shown(path: str | os.PathLike) -> str:
    """A path as messages name it (`readable`)."""
    return readable(os.fspath(path))


def _reason(e: OSError) -> str:
    return (e.strerror or str(e)).lower()


def _nearest_existing(p: Path) -> Path:
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def name_max(folder: str | os.PathLike) -> int:
    """The longest file name, in bytes, that `folder`'s file system takes."""
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):  # no pathconf (Windows), or unknown
        return NAME_MAX


def _check_length(path: Path, base: Path) -> None:
    """OutputError unless every component of `path` fits the file system (`base`: its
    nearest existing folder) and the whole fits PATH_MAX."""
    limit = name_max(base)
    for part in Path(os.path.abspath(path)).parts:
        n = len(os.fsencode(part))
        if n > limit:
            cut = readable(part) if n <= 60 else readable(part)[:40] + "..."
            raise OutputError(f"{shown(path)}: the name {cut!r} is {n} bytes long; a file "
                              f"name may have at most {limit} bytes here")
    total = len(os.fsencode(os.path.abspath(path)))
    if total >= PATH_MAX:
        raise OutputError(f"{shown(path)}: the path is {total} bytes long; at most "
                          f"{PATH_MAX - 1}")


def exists_message(path: str | os.PathLike) -> str:
    """The one line for an output kept because it exists (a dangling link included)."""
    what = ("exists (a symbolic link to a missing file)"
            if os.path.islink(path) and not os.path.exists(path) else "exists")
    return f"{shown(path)} {what}; not overwriting it (use --force)"


def check_output(path: str | Path, folder: bool = False, overwrite: bool = True) -> Path:
    """Refuse, before any work, an output that cannot be written: `path` is the file to be
    written (or, with folder=True, the folder to fill). Missing folders are fine (writing
    creates them) if the nearest existing one takes new files; nothing is created here."""
    path = Path(path)
    holder = path if folder else path.parent
    base = _nearest_existing(Path(os.path.abspath(holder)))
    _check_length(path, base)  # first: a stat of a name too long fails with ENAMETOOLONG
    if folder:
        if path.exists() and not path.is_dir():
            raise OutputError(f"{shown(path)}: exists and is not a folder")
    else:
        if path.is_dir():
            raise OutputError(f"{shown(path)}: is a folder, not a file name")
        if os.path.lexists(path) and not overwrite:
            raise OutputError(exists_message(path))
    if not base.is_dir():
        raise OutputError(f"{shown(path)}: cannot be written: {shown(base)} is a file, not a "
                          "folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=".argitasuna-probe.", dir=base)
    except OSError as e:
        raise OutputError(f"{shown(path)}: cannot be written: no new file can be made in "
                          f"{shown(base)} ({_reason(e)})") from None
    os.close(fd)
    os.unlink(probe)
    return path


def temp_prefix(name: str, limit: int = NAME_MAX) -> str:
    """mkstemp's prefix for a temporary file beside `name`: '.NAME.', NAME cut (by bytes)
    so that the whole temporary name, '.NAME.XXXXXXXX.tmp', has at most `limit` bytes."""
    raw = os.fsencode(name)[: max(1, limit - _TEMP_EXTRA)]
    return f".{os.fsdecode(raw)}."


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
    if os.path.lexists(path) and not overwrite:
        raise FileExistsError(exists_message(path))
    # SIGTERM becomes SystemExit before the temporary file exists, so no moment has a file
    # that the signal would leave behind (signal handlers can be set in the main thread only)
    main = threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGTERM, _on_sigterm) if main else None
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        prefix = temp_prefix(path.name, name_max(path.parent))
        fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=path.parent)
        if hasattr(os, "fchmod"):  # POSIX: the mode any new file gets, not 0600
            os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        if overwrite:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)  # fails if the name was taken meanwhile
            except FileExistsError:  # its message names the temporary file: name the user's
                raise FileExistsError(exists_message(path)) from None
            os.unlink(tmp)
    except BaseException as e:
        if tmp is not None and os.path.lexists(tmp):
            os.unlink(tmp)
        if isinstance(e, OSError) and not isinstance(e, FileExistsError | OutputError):
            raise OutputError(f"{shown(path)}: cannot be written: {_reason(e)}") from None
        raise
    finally:
        if main:
            signal.signal(signal.SIGTERM, signal.SIG_DFL if old is None else old)
    return path


def atomic_write_text(path: str | Path, text: str, overwrite: bool = True) -> Path:
    """`atomic_write` of a UTF-8 text (a report's Markdown or CSV)."""
    return atomic_write(path, lambda fh: fh.write(text.encode("utf-8")), overwrite)
