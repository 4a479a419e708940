"""The pixel inspector: how the pixel under the mouse (or pinned with a click) got its
colour, read from the cpu reference's record of the computation (`CpuRenderer.inspect`,
app/cpu/record.py); nothing here computes a term. Per fragment:

- Phong: the scanline of the normals (N_1, N_2, N_3, N_a, N_b, N_p), n = N_p / |N_p|, then
  the lighting at the pixel (per light l, h or r, n·l, d, c_spot, i_amb, i_diff, i_spec);
- Gouraud: no lighting inside the triangle: the vertices' colours I_1, I_2, I_3 (sorted by
  screen y, 1 at the top) and lesson 03's slide (y_s, x_a, x_b, I_a, I_b, x_p, I_p, ΔI and
  the value stepping reaches), with a small diagram of the triangle, the scan line, x_a,
  x_b and the pixel;
- flat: the provoking vertex (or, under E8, the centroid) and its lighting;
- fog, the blend inputs and the 8-bit result; beside the gpu pixel and the difference.
"""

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
    terms: object | None = None  # app.cpu.record.PixelRecord for this pixel
    pending: bool = False  # the cpu reference has not answered for this pixel yet
    gpu: np.ndarray | None = None  # (4,) uint8
    cpu: np.ndarray | None = None  # (4,) uint8


def num(x) -> str:
    x = float(x)
    if math.isnan(x):
        return "NaN"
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


def _lighting_rows(li, tr) -> list[tuple[str, str]]:
    rows = [("n", vec(li.n)), ("v", vec(li.v)), ("a_glob ⊗ m_amb", vec(li.a_glob)),
            ("m_emi", vec(li.m_emi))]
    for t in li.lights:
        j = t.index
        rows.append((f"  GL_LIGHT{j}", tr(t.type)))
        rows.append((f"  l{j}", vec(t.l)))
        if t.r is not None:
            rows.append((f"  r{j}", vec(t.r)))
        if t.h is not None:
            rows.append((f"  h{j}", vec(t.h)))
        rows.append((f"  n·l{j}", num(t.n_dot_l)))
        rows.append((f"  {t.spec_dot_name}{j}", num(t.spec_dot)))
        if t.type != "directional":
            rows.append((f"  dist{j}", num(t.distance)))
            rows.append((f"  d{j}", num(t.d)))
        if t.spot_cos is not None:
            rows.append((f"  -l·s_dir{j}", num(t.spot_cos)))
            rows.append((f"  c_spot{j}", num(t.c_spot)))
        rows.append((f"  i_amb{j}", vec(t.i_amb)))
        rows.append((f"  i_diff{j}", vec(t.i_diff)))
        rows.append((f"  i_spec{j}", vec(t.i_spec)))
        rows.append((f"  {tr('insp_share')}{j}", vec(t.total)))
    rows.append(("i_tot", vec(li.total)))
    if li.separate_specular:
        rows.append((tr("insp_secondary"), vec(li.secondary)))
    rows.append((tr("insp_clamped"), vec(li.color)))
    return rows


def _scanline_rows(f, tr) -> list[tuple[str, str]]:
    s = f.scanline
    q = s.quantity
    # where the two y meet: the scan line's y counts up (GL's window, the lecture's slide),
    # the header's pixel row down from the top
    rows = [(tr("insp_y_up", y_s=num(s.y_s)), ""),
            (tr("insp_scanline"), tr(f"insp_scanline_{q}"))]
    for k in range(3):
        rows.append((f"{q}_{k + 1}", vec(s.values[k])))
        rows.append((f"  (x_{k + 1}, y_{k + 1})", vec((s.x[k], s.y[k]))))
    a0, a1 = s.edge_a
    rows += [("y_s", num(s.y_s)),
             (f"x_a ({a0}-{a1})", num(s.x_a)), (f"{q}_a", vec(s.i_a)),
             ("x_b (1-3)", num(s.x_b)), (f"{q}_b", vec(s.i_b)),
             ("x_p", num(s.x_p)), (f"{q}_p", vec(s.i_p)),
             (f"Δ{q}", vec(s.d_i)),
             (tr("insp_steps").format(n=s.steps, x=num(s.x_start)), vec(s.i_stepped))]
    if f.interpolation == "perspective":
        rows.append((tr("insp_weights"), vec(f.weights)))
        rows.append((tr("insp_weights_screen"), vec(s.lam)))
        rows.append((tr("insp_perspective_diff"), vec(f.perspective_difference)))
    return rows


def fragment_lines(f, tr) -> list[tuple[str, str]]:
    """(name, value) rows for one fragment record."""
    rows: list[tuple[str, str]] = []
    rows.append((tr("insp_shading"), f"{tr('shading_' + f.shading)}, "
                 f"{tr('interp_' + f.interpolation)}"))
    if not f.lit:
        rows.append((tr("insp_unlit"), vec(f.color)))
    elif f.shading == "gouraud":
        rows.append((tr("insp_gouraud"), ""))
        order = f.scanline.order if f.scanline is not None else (0, 1, 2)
        for rank, corner in enumerate(order):
            v = f.vertex_lighting[corner]
            rows.append((f"  i_tot,{rank + 1}", vec(v.total)))
        if f.scanline is not None:
            rows += _scanline_rows(f, tr)
        else:
            rows.append((tr("insp_scanline"), tr(f"insp_none_{f.scanline_note}")))
    elif f.shading == "phong":
        if f.scanline is not None:
            rows += _scanline_rows(f, tr)
        rows.append((tr("insp_at_pixel"), ""))
        rows += _lighting_rows(f.lighting, tr)
    else:
        where = (tr("insp_provoking").format(k=f.provoking + 1) if f.flat_at == "provoking"
                 else tr("insp_centroid"))
        rows.append((where, ""))
        rows += _lighting_rows(f.lighting, tr)
    rows.append((tr("insp_color"), vec(f.color)))
    if f.fog is not None:
        rows.append(("z_fog", num(f.fog.z)))
        rows.append((tr("fog_factor"), num(f.fog.f)))
        if f.fog.phi is not None:
            rows.append(("φ", num(f.fog.phi)))
        rows.append((tr("insp_after_fog"), vec(f.fog.after)))
    b = f.blend
    if b.src_factor is not None:
        rows.append(("glBlendFunc", f"GL_{b.src_factor}, GL_{b.dst_factor}"))
        rows.append((tr("blend_src"), vec(b.src)))
        rows.append((tr("blend_dst"), vec(b.dst)))
        rows.append(("σ, δ", f"{vec(b.sigma)}, {vec(b.delta)}"))
    rows.append((tr("blend_result"), f"{vec(b.result)} → {rgba8(b.rgba8)}"))
    return rows


def term_lines(record, tr) -> list[tuple[str, str]]:
    """(name, value) rows for one inspect() result; the same rows the test checks."""
    rows: list[tuple[str, str]] = []
    for k, f in enumerate(record.fragments):
        face = tr("front_face") if f.front else tr("back_face")
        rows.append((f"— {tr('fragment')} {k}", f"{f.name}, {face}, z = {num(f.depth)}"))
        rows += fragment_lines(f, tr)
    return rows


# --- Lesson 03's slide ---------------------------------------------------------------------


def diagram_geometry(scanline, box: tuple[float, float]):
    """The slide's drawing in a box of (width, height) pixels: the triangle's corners 1, 2,
    3, the scan line's ends, x_a, x_b and the pixel, as box coordinates (y down; the
    record's y is GL's, up). The triangle is scaled to fit with a margin, keeping its
    shape."""
    xs, ys = np.array(scanline.x), np.array(scanline.y)
    w, h = box
    margin = 14.0
    span = max(xs.max() - xs.min(), ys.max() - ys.min(), 1e-9)
    scale = min((w - 2 * margin) / span, (h - 2 * margin) / span)
    cx = margin + (w - 2 * margin - (xs.max() - xs.min()) * scale) / 2

    def at(x, y):
        return (cx + (x - xs.min()) * scale, margin + (ys.max() - y) * scale)

    corners = [at(x, y) for x, y in zip(xs, ys, strict=True)]
    return {"corners": corners, "a": at(scanline.x_a, scanline.y_s),
            "b": at(scanline.x_b, scanline.y_s), "p": at(scanline.x_p, scanline.y_s),
            "line": (at(min(xs.min(), scanline.x_a, scanline.x_b), scanline.y_s),
                     at(max(xs.max(), scanline.x_a, scanline.x_b), scanline.y_s))}


def draw_diagram(scanline, width: float) -> None:
    """The triangle with vertices 1, 2, 3, the scan line y_s, x_a, x_b and the pixel x_p,
    drawn with the window's draw list (the lecture's slide, with this pixel's triangle)."""
    height = min(width * 0.75, 220.0)
    origin = imgui.get_cursor_screen_pos()
    g = diagram_geometry(scanline, (width, height))
    dl = imgui.get_window_draw_list()

    def p(xy):
        return imgui.ImVec2(origin.x + xy[0], origin.y + xy[1])

    col = imgui.get_color_u32
    white, grey = col(imgui.ImVec4(0.9, 0.9, 0.9, 1.0)), col(imgui.ImVec4(0.6, 0.6, 0.6, 1.0))
    yellow, red = col(imgui.ImVec4(1.0, 0.85, 0.2, 1.0)), col(imgui.ImVec4(1.0, 0.35, 0.3, 1.0))
    c = [p(v) for v in g["corners"]]
    dl.add_triangle(c[0], c[1], c[2], white, 1.5)
    for k, v in enumerate(c):
        dl.add_text(imgui.ImVec2(v.x + 4, v.y - 14 if k == 0 else v.y), white, str(k + 1))
    dl.add_line(p(g["line"][0]), p(g["line"][1]), grey, 1.0)
    dl.add_text(imgui.ImVec2(p(g["line"][0]).x - 2, p(g["line"][0]).y - 15), grey, "y_s")
    for key, label, colour in (("a", "a", yellow), ("b", "b", yellow), ("p", "p", red)):
        v = p(g[key])
        dl.add_circle_filled(v, 4.0 if key == "p" else 3.0, colour)
        dl.add_text(imgui.ImVec2(v.x - 4, v.y + 4), colour, label)
    imgui.dummy(imgui.ImVec2(width, height))


def draw(pc: PanelContext, data: InspectorData) -> bool:
    """Returns True when the user unpinned the pixel."""
    tr = pc.tr
    unpin = False
    if data.pixel is None:
        imgui.text_wrapped(tr("inspector_hint"))
        return False
    p = data.pixel
    # every line wraps: at 1280x720 the inspector is a narrow column (values were cut)
    imgui.text_wrapped(f"{tr('pixel')} ({p.x}, {p.y})  [{tr('view_' + p.view)}]")
    if data.pinned:
        if pc.w.fits_beside(tr("unpin")):
            imgui.same_line()
        if pc.w.small_button("inspector.unpin", tr("unpin")):
            unpin = True
    imgui.push_text_wrap_pos(0.0)
    imgui.text_disabled(tr("insp_row_from_top", row=p.y))
    if data.gpu is not None:
        imgui.text(f"{tr('gpu_value')}: {rgba8(data.gpu)}")
    if data.cpu is not None:
        imgui.text(f"{tr('cpu_value')}: {rgba8(data.cpu)}")
    if data.gpu is not None and data.cpu is not None:
        d = np.abs(data.gpu.astype(int) - data.cpu.astype(int))
        imgui.text(f"{tr('difference')}: {rgba8(d)}  (max {int(d.max())}/255)")
    imgui.pop_text_wrap_pos()
    if data.pending or data.terms is None:
        imgui.text_disabled(tr("computing"))
        return unpin
    frags = data.terms.fragments
    if not frags:
        imgui.text_disabled(tr("background"))
    top = data.terms.top
    if top is not None and top.scanline is not None:
        draw_diagram(top.scanline, max(min(imgui.get_content_region_avail().x, 320.0), 120.0))
    if frags:
        draw_rows(term_lines(data.terms, tr))
    return unpin


def draw_withheld(pc: PanelContext, data: InspectorData, number: int) -> tuple[bool, bool]:
    """The inspector while predict exercise `number` is open and unanswered: the pixel, not
    its values or computation (they are the answer). Returns (unpin, show it anyway)."""
    tr = pc.tr
    if data.pixel is None:
        imgui.text_wrapped(tr("inspector_hint"))
    else:
        p = data.pixel
        imgui.text_wrapped(f"{tr('pixel')} ({p.x}, {p.y})  [{tr('view_' + p.view)}]")
    unpin = data.pinned and pc.w.small_button("inspector.unpin", tr("unpin"))
    imgui.push_text_wrap_pos(0.0)
    imgui.text_disabled(tr("insp_withheld", n=number))
    imgui.pop_text_wrap_pos()
    pc.w.values["inspector.withheld"] = number
    return bool(unpin), pc.w.small_button("inspector.show_anyway", tr("insp_show_anyway"))


def draw_rows(rows: list[tuple[str, str]], wid: str = "inspector.terms",
              wrap: bool = True) -> None:
    """The record's (name, value) rows in two-column tables; a row without a value is a
    heading between them. wrap: both columns wrap in a panel (a vector breaks between its
    numbers: nothing is cut, the panel never scrolls sideways), the name column at most 42 %
    of it; else the lines stay whole and the name column takes its widest name, as a tooltip
    needs (it sizes itself to its content, and wrapped text would fold it up)."""
    flags = imgui.TableFlags_.row_bg | imgui.TableFlags_.borders_inner_v
    text = imgui.text_wrapped if wrap else imgui.text
    table = 0
    open_ = False
    for name, value in rows:
        if value == "":
            if open_:
                imgui.end_table()
                open_ = False
            text(name)
            continue
        if not open_:
            open_ = imgui.begin_table(f"{wid}.{table}", 2, flags)
            table += 1
            if not open_:
                continue
            if wrap:
                width = min(imgui.get_font_size() * 9.0,
                            imgui.get_content_region_avail().x * 0.42)
            else:
                width = min(max(imgui.calc_text_size(n).x for n, v in rows if v) + 12.0,
                            imgui.get_font_size() * 12.0)
            imgui.table_setup_column("name", imgui.TableColumnFlags_.width_fixed, width)
            imgui.table_setup_column("value", imgui.TableColumnFlags_.width_stretch)
        imgui.table_next_row()
        imgui.table_next_column()
        text(name)
        imgui.table_next_column()
        text(value)
    if open_:
        imgui.end_table()
