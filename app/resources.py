"""Where the files Argitasuna reads at run time are: the lessons and the materials table.

They live at the top of the repository (`lessons/`, `assets/`). A wheel (`pip install .`,
pipx) carries them inside the package as `app/_data/lessons` and `app/_data/assets`
(pyproject.toml maps them in); a checkout or an editable install reads the repository's.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


class ResourceError(RuntimeError):
    """The installation lacks a data folder it should have."""


def _data_folder(name: str) -> Path:
    packaged = Path(str(resources.files("app") / "_data" / name))
    if packaged.is_dir():
        return packaged
    checkout = Path(__file__).resolve().parent.parent / name
    if checkout.is_dir():
        return checkout
    raise ResourceError(
        f"the {name}/ folder is missing from this installation (looked in {packaged} and "
        f"{checkout}); reinstall Argitasuna"
    )


def lessons_dir() -> Path:
    return _data_folder("lessons")


def materials_path() -> Path:
    return _data_folder("assets") / "materials.toml"
