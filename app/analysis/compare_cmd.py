"""`argitasuna compare LESSON [-o DIR]`: one scene through every renderer, measured against
the cpu reference, with the images and difference heat maps written to DIR."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..cli_common import (
    add_output_arguments,
    add_target_arguments,
    claim_outputs,
    open_target,
    say,
    shown,
)
from ..core.frame import write_png_atomic
from ..cpu.pipeline import CpuRenderer
from ..fixed.glcode import fixed_verdict
from ..renderers import make_renderer
from .metrics import Metrics, against_cpu, comparison_band, diff_heatmap

HEAT_FULL_SCALE = 8  # 1/255 units at the top of the heat map's scale


def fixed_applies(scene) -> tuple[bool, str]:
    """Whether Mesa's fixed function draws this scene as specified, and if not, why: the
    one rule the viewer and the fixed renderer's call list follow (`glcode.fixed_verdict`)."""
    verdict = fixed_verdict(scene)
    return verdict.applies, verdict.why


def run_compare(scene, size, renderers=("cpu", "gpu", "fixed"), snap: bool = True) -> dict:
    """Render with each renderer that applies; metrics of each against cpu (`snap`: the
    cpu's coverage as Mesa's, or exact)."""
    frames = {"cpu": CpuRenderer(snap=snap).render(scene, size)}
    skipped = {}
    for name in renderers:
        if name == "cpu":
            continue
        if name == "fixed":
            ok, why = fixed_applies(scene)
            if not ok:
                skipped[name] = why
                continue
        frames[name] = make_renderer(name).render(scene, size)
    ref = frames["cpu"]
    metrics = {name: against_cpu(ref, f.rgba8) for name, f in frames.items() if name != "cpu"}
    return {"frames": frames, "metrics": metrics, "skipped": skipped,
            "band": comparison_band(ref)}


def compare_files(out: Path, stem: str, scene) -> list[Path]:
    """The files `compare -o out` writes for `scene`: each renderer's picture, each heat
    map against the cpu, the masked band."""
    names = ["cpu", "gpu"] + (["fixed"] if fixed_applies(scene)[0] else [])
    return ([out / f"{stem}-{n}.png" for n in names]
            + [out / f"{stem}-diff-{n}.png" for n in names if n != "cpu"]
            + [out / f"{stem}-band.png"])


def cmd_compare(args) -> int:
    target = open_target(args)
    path, scene, size = target.path, target.scene, target.size
    out, stem = (Path(args.output) if args.output else None), path.stem
    if out is not None:  # every file it will write, before rendering
        claim_outputs(compare_files(out, stem, scene), args.force)
    result = run_compare(scene, size, snap=not args.exact)
    masked = (f"silhouette band of {result['band'].sum()} px masked" if result["band"].any()
              else "every pixel compared")
    say(f"{shown(path.name)} at {size[0]}x{size[1]}: against the cpu reference, in 1/255 "
        f"units ({masked}{'; exact cpu coverage' if args.exact else ''})")
    say(f"{'renderer':10s} {Metrics.HEADER} {'ms':>7s}")
    say(f"{'cpu':10s} {'(reference)':>49s} {1000 * result['frames']['cpu'].seconds:7.1f}")
    for name, m in result["metrics"].items():
        say(f"{name:10s} {m.row()} {1000 * result['frames'][name].seconds:7.1f}")
    for name, why in result["skipped"].items():
        say(f"{name:10s} not compared: {why}")
    if out is not None:
        keep = {"overwrite": args.force}
        ref = result["frames"]["cpu"].rgba8
        for name, frame in result["frames"].items():
            write_png_atomic(out / f"{stem}-{name}.png", frame.rgba8, **keep)
            if name != "cpu":
                heat = diff_heatmap(ref, frame.rgba8, HEAT_FULL_SCALE, scale_bar=True).rgba8
                write_png_atomic(out / f"{stem}-diff-{name}.png", heat,
                                 {"scale": f"grey equal, dark 1 .. pale yellow "
                                           f"{HEAT_FULL_SCALE}/255"}, **keep)
        band = np.repeat(result["band"][..., None].astype(np.uint8) * 255, 4, axis=2)
        band[..., 3] = 255
        write_png_atomic(out / f"{stem}-band.png", band, **keep)
        say(f"images in {shown(out)}/ (heat maps: grey where equal or 1/255 apart, colour "
            f"from 2/255 .. pale yellow >= {HEAT_FULL_SCALE}/255)")
    return 0


def register(sub) -> None:
    p = sub.add_parser("compare", help="all renderers against the cpu reference")
    add_target_arguments(p)
    add_output_arguments(p, folder=True, help="folder for the images and heat maps "
                         "(missing folders are created)")
    p.add_argument("--exact", action="store_true",
                   help="cpu coverage by exact float64 edge functions instead of Mesa's "
                        "snapped vertices (silhouettes are then masked)")
    p.set_defaults(func=cmd_compare)
