"""An ordinary install works: a wheel built from this checkout, installed into a virtual
environment of its own and run from another folder, has its lessons and materials table and
renders with every renderer. And pyproject.toml lists every package under app/."""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import tomllib
import venv
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def test_pyproject_lists_every_package_under_app():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    on_disk = {
        ".".join(init.parent.relative_to(ROOT).parts)
        for init in (ROOT / "app").rglob("__init__.py")
        if "__pycache__" not in init.parts
    }
    data = {name for name in listed if name.startswith("app._data.")}
    assert listed - data == on_disk
    for name in data:  # each data package maps to a folder at the top of the repository
        assert (ROOT / config["package-dir"][name]).is_dir(), name


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A venv holding only the wheel; the dependencies come from this environment's
    site-packages through a plain path line (not its .pth files, so not our editable
    install), since a test may not download anything."""
    work = tmp_path_factory.mktemp("wheel")
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
         "--disable-pip-version-check", "-q", "-w", str(work / "dist"), str(ROOT)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert build.returncode == 0, build.stderr
    (wheel,) = (work / "dist").glob("argitasuna-*.whl")
    env_dir = work / "env"
    venv.create(env_dir, with_pip=False)
    python = env_dir / "bin" / "python"
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True, text=True, check=True,
    ).stdout.strip()  # fmt: skip
    Path(site, "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    install = subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps",
         "--disable-pip-version-check", "-q", str(wheel)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert install.returncode == 0, install.stderr
    return env_dir


def _run(env_dir: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run(
        [str(env_dir / "bin" / "argitasuna"), *args],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip


@pytest.mark.slow
def test_the_installed_wheel_reads_its_own_data_and_not_the_checkout(installed, tmp_path):
    where = subprocess.run(
        [str(installed / "bin" / "python"), "-c",
         "import app, app.resources as r; print(app.__file__); print(r.lessons_dir()); "
         "print(r.materials_path())"],
        cwd=tmp_path, capture_output=True, text=True, check=True,
    ).stdout.split()  # fmt: skip
    for path in where:
        assert Path(path).is_relative_to(installed), path
    listed = _run(installed, tmp_path, "lessons")
    assert listed.returncode == 0, listed.stderr
    names = [line.split()[0] for line in listed.stdout.splitlines()]
    assert names == sorted(p.stem for p in (ROOT / "lessons").glob("*.toml"))
    version = _run(installed, tmp_path, "--version")
    assert version.returncode == 0 and version.stdout.startswith("argitasuna "), version


@pytest.mark.slow
@pytest.mark.parametrize("renderer", ["cpu", "gpu", "fixed"])
def test_the_installed_wheel_renders_a_lesson(installed, tmp_path, renderer):
    out = tmp_path / f"{renderer}.png"
    result = _run(installed, tmp_path, "render", "14", "-o", out.name, "--renderer", renderer,
                  "--size", "96x64")  # fmt: skip
    assert result.returncode == 0, result.stderr
    pixels = np.asarray(Image.open(out).convert("RGB"))
    assert pixels.shape == (64, 96, 3)
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 20  # teapots in materials, not a blank
