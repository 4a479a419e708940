"""The error-against-time report: a reduced run, and what its numbers must show."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.analysis import exact
from app.analysis import report as rp
from app.cli import main
from app.cpu.pipeline import CpuRenderer, render


@pytest.fixture(scope="module")
def quick():
    """One reduced run (64x64, sphere 8/32/128, teapot 2/8) shared by the tests below."""
    return rp.run_report(rp.quick_config(), progress=False)


def _rows(report, **kw):
    return [r for r in report.rows if all(r[k] == v for k, v in kw.items())]


def test_every_error_and_time_is_finite(quick):
    assert quick.rows
    for r in quick.rows:
        assert math.isfinite(float(r["error_max"])), r
        assert math.isfinite(float(r["time_s"])) and float(r["time_s"]) > 0, r
        if r["unit"] == "1/255" and r["study"] in ("shading", "precision"):
            assert r["pixels"] > 100, r


def test_error_falls_with_tessellation_for_gouraud_and_phong(quick):
    checked = 0
    for kind in ("sphere", "teapot"):
        for renderer in ("gpu", "cpu"):
            for m in quick.config.shininess:
                for shading in ("gouraud", "phong"):
                    rows = sorted(_rows(quick, study="shading", object=kind, renderer=renderer,
                                        shininess=m, shading=shading),
                                  key=lambda r: r["tessellation"])
                    if not rows:
                        continue  # no gpu on this machine
                    errors = [r["error_rms"] for r in rows]
                    label = f"{kind} {renderer} {shading} m={m:g}: {errors}"
                    assert errors[-1] < 0.5 * errors[0], label
                    for coarse, fine in zip(errors, errors[1:], strict=False):
                        assert fine <= coarse * 1.02 + 0.02, label
                    checked += 1
    assert checked >= 8


def test_phong_on_a_fine_sphere_is_at_the_8_bit_floor(quick):
    # the exact reference and the renderers agree where tessellation no longer matters
    rows = _rows(quick, study="shading", object="sphere", shading="phong", tessellation=128)
    assert rows
    for r in rows:
        assert r["error_rms"] < 0.35 and r["error_max"] < 1.0, r


def test_float64_stepping_stays_below_1e_9_and_float32_grows(quick):
    step = [r for r in quick.rows if r["study"] == "stepping" and r["unit"] == "attribute"]

    def err(dtype, mode, span):
        (r,) = [r for r in step if (r["dtype"], r["mode"], r["span"]) == (dtype, mode, span)]
        return float(r["error_max"])

    assert err("float64", "incremental", 10000) < 1e-9
    assert err("float32", "incremental", 10000) > 10 * err("float32", "incremental", 100)
    assert err("float32", "incremental", 10000) > 100 * err("float32", "direct", 10000)
    assert err("float16", "incremental", 10000) > 0.1  # float16 stops moving


def test_float16_arithmetic_loses_more_at_high_shininess(quick):
    by = {(r["dtype"], r["shininess"]): float(r["error_max"]) for r in quick.rows
          if r["study"] == "arithmetic"}
    assert by[("float64", 128.0)] == 0.0
    assert by[("float32", 128.0)] < 0.01
    assert by[("float16", 128.0)] > by[("float16", 8.0)] > by[("float32", 8.0)]
    assert by[("float16", 1e4)] > by[("float16", 128.0)]


def test_conclusions_and_outputs_are_written(quick, tmp_path):
    paths = rp.write_report(quick, tmp_path)
    assert [p.name for p in paths] == ["report.csv", "report.md", "report.png", "stepping.png"]
    rows = rp.read_csv(paths[0])
    assert len(rows) == len(quick.rows)
    text = paths[1].read_text()
    assert "## Conclusions" in text and "Pareto front" in text
    assert "nan" not in text.split("## Conclusions")[1].split("##")[0]
    for png in paths[2:]:
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert any(r["pareto"] == "yes" for r in rows)


def test_progress_lines_go_to_stderr(capsys):
    config = rp.Config(size=(24, 24), sphere_segments=(8,), teapot_tessellations=(2,),
                       shininess=(8.0,), shadings=("gouraud",), renderers=("cpu",),
                       precision_segments=(), numeric_shininess=(8.0,), spans=(10,),
                       span_trials=1, cpu_repeats=1, quick=True)
    rp.run_report(config, progress=True)
    err = capsys.readouterr().err.splitlines()
    assert len(err) == rp.count_steps(config)
    assert err[0].startswith("[  1/") and err[-1].startswith(f"[{len(err):3d}/{len(err)}]")


def test_pareto_front_takes_the_faster_of_equal_errors():
    points = [(1.0, 10.0), (2.0, 5.0), (3.0, 5.05), (4.0, 1.0), (0.5, 20.0), (5.0, 2.0)]
    assert rp.pareto_front(points) == [4, 0, 1, 3]


def test_exact_sphere_reference_is_on_the_sphere():
    scene = rp.study_scene("sphere", 8, "phong", 8.0)
    ref = exact.reference(scene, (48, 48))
    p, n = ref.p_eye[ref.valid], ref.n_eye[ref.valid]
    centre = np.array([0.0, 0.0, -3.2])
    assert np.allclose(np.linalg.norm(p - centre, axis=1), 1.0, atol=1e-12)
    assert np.allclose(n, p - centre, atol=1e-12)
    assert np.isfinite(ref.rgba).all() and ref.valid.sum() > 500


def test_exact_teapot_reference_matches_a_fine_tessellation():
    scene = rp.study_scene("teapot", 32, "phong", 8.0)
    ref = exact.reference(scene, (64, 64), seed_tessellation=24)
    assert ref.valid.sum() > 0.95 * ref.covered.sum() > 500
    image = CpuRenderer().render(scene, (64, 64)).rgba8
    e_max, e_rms, px = rp.error_against(ref, image)
    assert px > 500 and e_rms < 0.6 and e_max < 4.0, (e_max, e_rms)


def test_frame_times_keep_the_last_ones():
    times = rp.FrameTimes(capacity=3)
    for t in (0.001, 0.002, 0.003, 0.010):
        times.add("gpu", t)
    assert times.series("gpu").tolist() == pytest.approx([2.0, 3.0, 10.0])
    assert times.median_ms("gpu") == pytest.approx(3.0)
    assert math.isnan(times.median_ms("cpu"))


def test_cpu_renderer_reshades_with_the_new_material():
    # the report times re-shades on one geometry pass (fixed in 80d3969: before it, a kept
    # CpuRenderer shaded a changed material with the pass's old one)
    dull = rp.study_scene("sphere", 32, "phong", 8.0)
    shiny = rp.study_scene("sphere", 32, "phong", 128.0)
    kept = CpuRenderer()
    kept.render(dull, (32, 32))
    again = kept.render(shiny, (32, 32)).rgba8
    assert np.array_equal(again, render(shiny, (32, 32)).rgba8)


def test_the_cli_writes_a_quick_report(tmp_path):
    assert main(["report", "--quick", "--quiet", "-o", str(tmp_path)]) == 0
    assert (tmp_path / "report.md").exists() and (tmp_path / "report.png").exists()


def test_without_force_a_file_made_during_the_run_is_kept(quick, tmp_path):
    """The command claims the names before its minutes of work; a file someone puts there
    meanwhile is not overwritten at the end (a FileExistsError, one line), with --force it is."""
    made = tmp_path / "report.md"
    made.write_text("mine")
    with pytest.raises(FileExistsError, match="report.md"):
        rp.write_report(quick, tmp_path, overwrite=False)
    assert made.read_text() == "mine"
    rp.write_report(quick, tmp_path, overwrite=True)
    assert "## Conclusions" in made.read_text()
