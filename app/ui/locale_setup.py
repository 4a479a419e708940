"""The en_US.UTF-8 locale that MicroTeX needs, made available without root.

Why: the formula overlay renders LaTeX with imgui_md (imgui_bundle's rich markdown), which
draws `$...$` and `$$...$$` with MicroTeX. MicroTeX constructs `std::locale("en_US.UTF-8")`
when it lays out a formula. On a fresh Debian machine only C, C.utf8 and POSIX exist, so that
constructor throws ("locale::facet::_S_create_c_locale name not valid"): imgui_md then shows
every formula as red raw `$...$` source, and `imgui_microtex.render` raises.

What: `ensure_microtex_locale()` checks whether the locale can be opened, exactly as
libstdc++ opens it (glibc's `newlocale`, which reads `LOCPATH` at each call). If it cannot, it
compiles the locale once with `localedef -i en_US -f UTF-8 DIR/en_US.UTF-8` (Debian's `locales`
data is enough, no root needed) into a cache directory, prepends DIR to `os.environ["LOCPATH"]`
and checks again. The result is cached for the process; the compiled locale stays on disk, so
later runs only pay the check (well under a millisecond in process).

Where DIR is: `$ARGITASUNA_LOCALE_DIR` if set, else `$XDG_CACHE_HOME/argitasuna/locale`
(`~/.cache/argitasuna/locale`), else `.locale/` in the project (ignored by git).

A side effect worth knowing: while `LOCPATH` is set, glibc looks up locales only in its
directories and no longer in the system's locale archive. C, C.UTF-8 and POSIX are built in;
the app uses no other locale. The variable is set only when en_US.UTF-8 was missing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

LOCALE_NAME = "en_US.UTF-8"  # the name MicroTeX asks for

_LC_ALL = 6  # glibc; libstdc++ calls newlocale(1 << LC_ALL, name, 0)
_LOCALEDEF_TIMEOUT_S = 120.0
_CHECK_TIMEOUT_S = 20.0

_lock = threading.Lock()
_result: bool | None = None


def locale_dirs() -> list[Path]:
    """The directories tried, in order, for the compiled locale."""
    dirs = []
    env = os.environ.get("ARGITASUNA_LOCALE_DIR")
    if env:
        dirs.append(Path(env))
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    dirs.append(Path(cache) / "argitasuna" / "locale")
    dirs.append(Path(__file__).resolve().parents[2] / ".locale")
    return dirs


def _libc():
    try:
        name = ctypes.util.find_library("c") or "libc.so.6"
        libc = ctypes.CDLL(name)
        libc.newlocale.restype = ctypes.c_void_p
        libc.newlocale.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_void_p]
        libc.freelocale.restype = None
        libc.freelocale.argtypes = [ctypes.c_void_p]
        return libc
    except (OSError, AttributeError):
        return None


def _usable_in_process(name: str = LOCALE_NAME) -> bool | None:
    """Can this process open `name` the way std::locale does? None: cannot tell (no glibc)."""
    libc = _libc()
    if libc is None:
        return None
    handle = libc.newlocale(1 << _LC_ALL, name.encode(), None)
    if not handle:
        return False
    libc.freelocale(handle)
    return True


def locale_works_in_subprocess(locpath: str | None, name: str = LOCALE_NAME) -> bool:
    """Does a fresh Python with LOCPATH=locpath (None: as this process has it) accept
    setlocale(LC_ALL, name)? Used as the check where ctypes cannot tell, and by the tests."""
    env = dict(os.environ)
    if locpath is not None:
        env["LOCPATH"] = locpath
    code = f"import locale; locale.setlocale(locale.LC_ALL, {name!r})"
    try:
        done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                              timeout=_CHECK_TIMEOUT_S, check=False)
    except (OSError, subprocess.SubprocessError):
        return False
    return done.returncode == 0


def _usable() -> bool:
    ok = _usable_in_process()
    if ok is None:
        ok = locale_works_in_subprocess(None)
    return ok


def _compiled(directory: Path) -> bool:
    return (directory / LOCALE_NAME / "LC_CTYPE").is_file()


def _compile_into(directory: Path) -> bool:
    """localedef into a temporary sibling, then rename: concurrent runs (test workers, two
    viewers) never see a half-written locale."""
    localedef = shutil.which("localedef")
    if localedef is None:
        return False
    try:
        directory.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".build-", dir=directory))
    except OSError:
        return False
    try:
        # -c: write the output even if localedef warns (it exits 1 on harmless warnings)
        subprocess.run([localedef, "-c", "-i", "en_US", "-f", "UTF-8", str(tmp / LOCALE_NAME)],
                       capture_output=True, timeout=_LOCALEDEF_TIMEOUT_S, check=False)
        if not _compiled(tmp):
            return False
        try:
            os.rename(tmp / LOCALE_NAME, directory / LOCALE_NAME)
        except OSError:
            pass  # another process got there first
        return _compiled(directory)
    except (OSError, subprocess.SubprocessError):
        return False
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _use(directory: Path) -> bool:
    """Prepend `directory` to LOCPATH and check; undo the change if it does not help."""
    old = os.environ.get("LOCPATH")
    parts = [str(directory)] + ([p for p in old.split(":") if p] if old else [])
    os.environ["LOCPATH"] = ":".join(dict.fromkeys(parts))
    if _usable():
        return True
    if old is None:
        os.environ.pop("LOCPATH", None)
    else:
        os.environ["LOCPATH"] = old
    return False


def _ensure() -> bool:
    if _usable():
        return True
    dirs = locale_dirs()
    for directory in dirs:  # an earlier run may have compiled it already
        if _compiled(directory) and _use(directory):
            return True
    for directory in dirs:
        if _compile_into(directory) and _use(directory):
            return True
    return False


def ensure_microtex_locale() -> bool:
    """True when MicroTeX can open en_US.UTF-8 in this process (compiling it into a cache
    directory and setting LOCPATH the first time it is needed); False when that is
    impossible here, and formulas must be shown as plain text. Never raises; the answer is
    cached for the process. Call it before the first formula is rendered."""
    global _result
    if _result is not None:
        return _result
    with _lock:
        if _result is None:
            try:
                _result = _ensure()
            except Exception:  # noqa: BLE001 - a missing locale must never stop the viewer
                _result = False
    return _result


def _forget() -> None:
    """Forget the cached answer (tests)."""
    global _result
    with _lock:
        _result = None


__all__ = ["LOCALE_NAME", "ensure_microtex_locale", "locale_dirs", "locale_works_in_subprocess"]
