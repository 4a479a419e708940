"""The stiff and extreme cases: every guarded output finite, and the traps really trapped."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.analysis import stability as stb


@pytest.fixture(scope="module")
def results():
    return {r.case.key: r for r in stb.run_stability(progress=False)}


def test_every_case_of_the_catalogue_is_there(results):
    for key in ("pow-negative", "pow-zero-zero", "halfway-zero", "shininess-1e+04",
                "shininess-1e+07", "normal-interpolated", "normal-scaled", "normal-cancelling",
                "attenuation-zero", "attenuation-at-light", "fog-linear-start-end-3",
                "fog-exp-3e+38", "fog-exp-0", "degenerate-triangle", "long-spans",
                "additive-blend", "near-0.0001", "near-0.5", "w-zero"):
        assert key in results


def test_no_nan_or_inf_in_any_guarded_output(results):
    ran = 0
    for key, r in results.items():
        assert np.isfinite(r.reference.rgba).all(), key
        for kind, o in r.outcomes.items():
            assert not o.error, f"{kind} crashed on {key}: {o.error}"
            if not o.applies:
                continue
            ran += 1
            assert o.nan == 0 and o.inf == 0, f"{kind} on {key}: {o.nan} NaN, {o.inf} inf"
            if o.float_image is not None:
                assert np.isfinite(o.float_image).all(), f"{kind} on {key}"
            assert math.isfinite(o.error_max), f"{kind} on {key}"
    assert ran >= 2 * len(results)  # cpu everywhere, and at least one more renderer


def test_cpu_matches_the_careful_reference_in_every_case(results):
    for key, r in results.items():
        o = r.outcomes["cpu"]
        # z = end exactly (LINEAR fog with start == end) is a step: rounding may pick a side
        assert o.error_max <= 0.5 + 1e-9 or key == "fog-linear-start-end-3", (key, o.error_max)


def test_zero_to_the_zero_is_one(results):
    # back face, n.l = 0.8, n (.) h = 0, shininess 0: 0.3 * 0.8 + 0.5 * 1 = 0.74 -> 189
    r = results["pow-zero-zero"]
    assert r.reference_centre[:3] == (189, 189, 189)
    for kind in ("cpu", "gpu"):
        if r.outcomes[kind].applies:
            assert r.outcomes[kind].centre[:3] == (189, 189, 189), kind


def test_the_lecture_form_of_pow_gives_nan_on_the_cpu(results):
    lec = results["pow-negative"].lecture_outcomes["cpu"]
    assert lec.nan > 0  # max(0, (r.v)^2.5) with r.v < 0, as the lecture writes it (E2)
    assert "NaN" in results["pow-negative"].lecture


def test_gpu_float_target_does_not_clamp_additive_blending(results):
    o = results["additive-blend"].outcomes["gpu"]
    if not o.applies:
        pytest.skip(o.why_not)
    assert o.error_max <= 0.5  # the 8-bit image clamps
    assert o.error_float_max > 100  # 1.4 on RGBA32F against 1.0


def test_a_tiny_near_plane_z_fights_and_a_sensible_one_does_not(results):
    tiny, sensible = results["near-0.0001"], results["near-0.5"]
    assert tiny.outcomes["cpu"].off == 0  # float64 depth never fights
    if tiny.outcomes["gpu"].applies:
        assert tiny.outcomes["gpu"].off > 50
        assert sensible.outcomes["gpu"].off == 0


def test_the_rasterizers_never_divide_by_a_horizontal_edge(results):
    details = " ".join(results["degenerate-triangle"].details)
    assert "FloatingPointError" not in details and "weights finite: True" in details


def test_careful_pow_keeps_the_precision_pow_loses():
    m = 1e7
    theta = np.array([1e-4, 3e-4, 6e-4])
    exact = np.exp(0.5 * m * np.log1p(-np.sin(theta) ** 2))
    got = stb.careful_pow_near_one(np.cos(theta), np.sin(theta) ** 2, m)
    assert np.allclose(got, exact, rtol=1e-12)
    assert stb.careful_pow_near_one(np.array([0.0]), np.array([1.0]), 0.0)[0] == 1.0


def test_outputs_are_written(results, tmp_path):
    paths = stb.write_stability(list(results.values()), tmp_path, 1.0, "test machine")
    text = paths[0].read_text()
    assert "## Findings" in text and "| case |" in text
    assert paths[1].read_text().startswith("case,form,renderer")
    pngs = [p for p in paths if p.suffix == ".png"]
    assert len(pngs) == len(results)


def test_without_force_a_file_made_during_the_run_is_kept(results, tmp_path):
    made = tmp_path / "stability.csv"
    made.write_text("mine")
    with pytest.raises(FileExistsError, match="stability.csv"):
        stb.write_stability(list(results.values()), tmp_path, 1.0, "m", overwrite=False)
    assert made.read_text() == "mine"
