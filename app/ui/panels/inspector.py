"""The pixel inspector: at the pixel under the mouse (or pinned with a click) every term the
cpu reference computed there (`CpuRenderer.inspect`): n, v, per light l, r or h, n·l, d,
c_spot, i_amb, i_diff, i_spec; a_glob, m_emi; the fog factor; the blend inputs and result;
beside the gpu pixel and the difference."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from imgui_bundle import imgui

from ..state import PanelContext, Pixel


@dataclass
class InspectorData:
    pixel: Pixel | None = None
    pinned: bool = False
    terms: dict | None = None  # CpuRenderer.inspect's result for this pixel
    pending: bool = False  # the cpu reference has not answered for this pixel yet
    gpu: np.ndarray | None = None  # (4,) uint8
    cpu: np.ndarray | None = None  # (4,) uint8


def num(x) -> str:
    x = float(x)
    if math.isinf(x):
        return "∞" if x > 0 else "-∞"
    if abs(x) < 5e-6:  # rounding noise of a zero
        return "0"
    return f"{x:.4g}"


def vec(v) -> str:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    return "(" + ", ".join(num(c) for c in a) + ")"


def rgba8(v) -> str:
    return "(" + ", ".join(str(int(c)) for c in np.asarray(v).reshape(-1)) + ")"


def first(v):
    """Terms come per point (arrays of length 1): the one value."""
    a = np.asarray(v)
    return a[0] if a.ndim and a.shape[0] == 1 else a


def term_lines(terms: dict, lang: str, tr) -> list[tuple[str, str]]:
    """(name, value) rows for one inspect() result; the same rows the test checks."""
    rows: list[tuple[str, str]] = []
    for k, frag in enumerate(terms.get("fragments", [])):
        face = tr("front_face") if frag.get("front", True) else tr("back_face")
        rows.append((f"— {tr('fragment')} {k}", f"{frag.get('name', '')}, {face}, "
                     f"z = {num(frag.get('depth', 0.0))}"))
        t = frag.get("terms")
        if t:
            rows.append(("n", vec(first(t["n"]))))
            rows.append(("v", vec(first(t["v"]))))
            rows.append(("a_glob (x) m_amb", vec(t["a_glob"])))
            rows.append(("m_emi", vec(t["m_emi"])))
            for li in t.get("lights", []):
                j = li["index"]
                rows.append((f"  GL_LIGHT{j}", tr(li["type"])))
                rows.append((f"  l{j}", vec(first(li["l"]))))
                if "r" in li:
                    rows.append((f"  r{j}", vec(first(li["r"]))))
                if "h" in li:
                    rows.append((f"  h{j}", vec(first(li["h"]))))
                rows.append((f"  n·l{j}", num(first(li["n_dot_l"]))))
                if li["type"] != "directional":
                    rows.append((f"  dist{j}", num(first(li["distance"]))))
                    rows.append((f"  d{j}", num(first(li["d"]))))
                if li["type"] == "spot":
                    rows.append((f"  c_spot{j}", num(first(li["c_spot"]))))
                rows.append((f"  i_amb{j}", vec(first(li["i_amb"]))))
                rows.append((f"  i_diff{j}", vec(first(li["i_diff"]))))
                rows.append((f"  i_spec{j}", vec(first(li["i_spec"]))))
        if "fog_f" in frag:
            rows.append((tr("before_fog"), vec(frag["color_before_fog"])))
            rows.append(("z_fog", num(frag["fog_z"])))
            rows.append((tr("fog_factor"), num(frag["fog_f"])))
            if "fog_phi" in frag:
                rows.append(("φ", num(frag["fog_phi"])))
        if frag.get("blend"):
            src, dst = frag["blend"]
            rows.append(("glBlendFunc", f"GL_{src}, GL_{dst}"))
            rows.append((tr("blend_src"), vec(frag["src"])))
            rows.append((tr("blend_dst"), vec(frag["dst"])))
        rows.append((tr("blend_result"), vec(frag["result"])))
    return rows


def draw(pc: PanelContext, data: InspectorData) -> bool:
    """Returns True when the user unpinned the pixel."""
    tr = pc.tr
    unpin = False
    if data.pixel is None:
        imgui.text_wrapped(tr("inspector_hint"))
        return False
    p = data.pixel
    imgui.text(f"{tr('pixel')} ({p.x}, {p.y})  [{tr('view_' + p.view)}]")
    if data.pinned:
        imgui.same_line()
        if pc.w.small_button("inspector.unpin", tr("unpin")):
            unpin = True
    if data.gpu is not None:
        imgui.text(f"{tr('gpu_value')}: {rgba8(data.gpu)}")
    if data.cpu is not None:
        imgui.text(f"{tr('cpu_value')}: {rgba8(data.cpu)}")
    if data.gpu is not None and data.cpu is not None:
        d = np.abs(data.gpu.astype(int) - data.cpu.astype(int))
        imgui.text(f"{tr('difference')}: {rgba8(d)}  (max {int(d.max())}/255)")
    if data.pending or data.terms is None:
        imgui.text_disabled(tr("computing"))
        return unpin
    frags = data.terms.get("fragments", [])
    if not frags:
        imgui.text_disabled(tr("background"))
    flags = imgui.TableFlags_.row_bg | imgui.TableFlags_.borders_inner_v
    if frags and imgui.begin_table("inspector.terms", 2, flags):
        for name, value in term_lines(data.terms, pc.ui.lang, tr):
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text(name)
            imgui.table_next_column()
            imgui.text(value)
        imgui.end_table()
    return unpin
