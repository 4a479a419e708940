"""`argitasuna inspect LESSON --pixel X,Y [--variant N] [--size WxH] [--json]`: how the cpu
reference made one pixel, without the viewer (for tests, and for a lecturer preparing the
numbers of a slide). The same record the pixel inspector shows (app/cpu/record.py).

The JSON has, at the top, `rgba8` (what the cpu renderer writes at the pixel), and per
fragment in write order `object`, `shading`, `interpolation`, `color` (RGBA before fog and
blending), `lighting` (the equation where it was evaluated), for Gouraud and Phong a
`scanline` object (I1, I2, I3, y1, y2, y3, ys, xa, xb, xp, Ia, Ib, Ip, dI, ...; under
Phong the I's are the normals N; positions in GL window coordinates, y up from the bottom
edge, so y1 >= y2 >= y3 with vertex 1 at the top), `fog` and `blend`. Infinite or NaN
numbers are null.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import fields, is_dataclass

import numpy as np

from .cli_common import (
    UsageError,
    add_target_arguments,
    open_target,
    say,
)
from .cpu.pipeline import CpuRenderer


def parse_pixel(text: str) -> tuple[int, int]:
    try:
        x, y = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected X,Y (column, row from the top), "
                                         "e.g. 120,80") from None
    return x, y


def _plain(v):
    """JSON-ready: arrays to lists, inf and NaN to None, dataclasses to dicts."""
    if isinstance(v, np.ndarray):
        return [_plain(x) for x in v.tolist()]
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    if is_dataclass(v) and not isinstance(v, type):
        return {f.name: _plain(getattr(v, f.name)) for f in fields(v)}
    return v


def scanline_json(s) -> dict:
    """Lesson 03's slide under the lecture's names."""
    return {"quantity": s.quantity,
            "I1": _plain(s.values[0]), "I2": _plain(s.values[1]), "I3": _plain(s.values[2]),
            "x1": s.x[0], "x2": s.x[1], "x3": s.x[2], "y1": s.y[0], "y2": s.y[1], "y3": s.y[2],
            "corners": list(s.order), "edge_a": list(s.edge_a), "ys": s.y_s, "xa": s.x_a,
            "xb": s.x_b, "xp": s.x_p, "Ia": _plain(s.i_a), "Ib": _plain(s.i_b),
            "Ip": _plain(s.i_p), "dI": _plain(s.d_i), "x_start": s.x_start, "steps": s.steps,
            "I_stepped": _plain(s.i_stepped), "lambda_screen": _plain(s.lam)}


def fragment_json(f) -> dict:
    return {"object": f.name, "object_index": f.object, "triangle": f.triangle,
            "vertices": list(f.vertices), "front": f.front, "depth": f.depth, "layer": f.layer,
            "shading": f.shading, "interpolation": f.interpolation, "lit": f.lit,
            "weights": _plain(f.weights), "color": _plain(f.color),
            "lighting": _plain(f.lighting), "flat_at": f.flat_at, "provoking": f.provoking,
            "vertex_lighting": _plain(f.vertex_lighting),
            "vertex_values": _plain(f.vertex_values),
            "scanline": None if f.scanline is None else scanline_json(f.scanline),
            "scanline_note": f.scanline_note,
            "perspective_difference": _plain(f.perspective_difference),
            "fog": _plain(f.fog), "blend": _plain(f.blend)}


def record_json(record, lesson: str, variant: str | None) -> dict:
    return {"lesson": lesson, "variant": variant, "size": list(record.size),
            "pixel": [record.x, record.y], "rgba8": _plain(record.rgba8),
            "background": _plain(record.background),
            "fragments": [fragment_json(f) for f in record.fragments]}


def _v(a) -> str:
    return "(" + ", ".join("NaN" if math.isnan(x) else f"{x:.4f}"
                           for x in np.asarray(a, dtype=np.float64).reshape(-1)) + ")"


def record_text(record) -> list[str]:
    """A short reading of the record in the lecture's notation."""
    out = [f"pixel ({record.x}, {record.y}) of {record.size[0]}x{record.size[1]}: "
           f"rgba8 {tuple(int(c) for c in record.rgba8)}"]
    if not record.fragments:
        out.append("  background only")
    for k, f in enumerate(record.fragments):
        out.append(f"fragment {k}: {f.name} (object {f.object}), triangle {f.triangle}, "
                   f"{'front' if f.front else 'back'} face, {f.shading}, {f.interpolation}")
        li = f.lighting
        if li is not None:
            where = {"provoking": f"at the provoking vertex (corner {f.provoking})",
                     "centroid": "at the centroid, face normal (E8)"}.get(f.flat_at,
                                                                          "at the pixel")
            out.append(f"  lighting {where}: n = {_v(li.n)}")
            out.append(f"    a_glob (x) m_amb = {_v(li.a_glob)}   m_emi = {_v(li.m_emi)}")
            for t in li.lights:
                out.append(f"    GL_LIGHT{t.index} ({t.type}): n.l = {t.n_dot_l:.4f}  "
                           f"d = {t.d:.4f}  c_spot = {t.c_spot:.4f}")
                out.append(f"      i_amb = {_v(t.i_amb)}  i_diff = {_v(t.i_diff)}  "
                           f"i_spec = {_v(t.i_spec)}  share = {_v(t.total)}")
            out.append(f"    i_tot = {_v(li.total)}  clamped = {_v(li.color)}")
        if f.vertex_lighting is not None:
            out.append("  Gouraud: no lighting inside the triangle; the vertices' colours")
        s = f.scanline
        if s is not None:
            q = s.quantity
            for j in range(3):
                out.append(f"    {q}_{j + 1} = {_v(s.values[j])}  at (x, y) = "
                           f"({s.x[j]:.4f}, {s.y[j]:.4f})")
            out.append(f"    y_s = {s.y_s:.4f}  x_a = {s.x_a:.4f} (edge {s.edge_a[0]}"
                       f"{s.edge_a[1]})  x_b = {s.x_b:.4f} (edge 13)  x_p = {s.x_p:.4f}")
            out.append(f"    {q}_a = {_v(s.i_a)}  {q}_b = {_v(s.i_b)}  {q}_p = {_v(s.i_p)}")
            out.append(f"    d{q} = {_v(s.d_i)}: {s.steps} steps from x = {s.x_start:.4f} "
                       f"reach {_v(s.i_stepped)}")
            if f.interpolation == "perspective":
                out.append(f"    perspective-correct weights {_v(f.weights)}, screen-space "
                           f"{_v(s.lam)}: difference {_v(f.perspective_difference)}")
        elif f.scanline_note and f.scanline_note not in ("flat", "unlit"):
            out.append(f"  no scanline: {f.scanline_note}")
        out.append(f"  colour before fog {_v(f.color)}")
        if f.fog is not None:
            phi = "" if f.fog.phi is None else f"  phi = {f.fog.phi:.4f}"
            out.append(f"  fog: z = {f.fog.z:.4f}  f = {f.fog.f:.4f}{phi}  -> {_v(f.fog.after)}")
        b = f.blend
        if b.src_factor is not None:
            out.append(f"  blend GL_{b.src_factor}, GL_{b.dst_factor}: src {_v(b.src)} "
                       f"dst {_v(b.dst)} -> {_v(b.result)}")
        out.append(f"  written: {tuple(int(c) for c in b.rgba8)}")
    return out


def cmd_inspect(args) -> int:
    target = open_target(args)
    size = target.size
    x, y = args.pixel
    if not (0 <= x < size[0] and 0 <= y < size[1]):
        raise UsageError(f"--pixel {x},{y}: outside the {size[0]}x{size[1]} image "
                         f"(x in 0..{size[0] - 1}, y in 0..{size[1] - 1}, row 0 at the top)")
    record = CpuRenderer().inspect(target.scene, size, x, y)
    if args.json:
        json.dump(record_json(record, str(target.path), target.variant), sys.stdout,
                  indent=1)  # ASCII
        sys.stdout.write("\n")
    else:
        say("\n".join(record_text(record)))
    return 0


def register(sub) -> None:
    p = sub.add_parser("inspect", help="how the cpu reference made one pixel (the inspector)")
    add_target_arguments(p)
    p.add_argument("--pixel", required=True, type=parse_pixel,
                   help="X,Y: column and row (row 0 at the top)")
    p.add_argument("--json", action="store_true", help="the whole record as JSON")
    p.set_defaults(func=cmd_inspect)
