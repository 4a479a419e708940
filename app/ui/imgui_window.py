"""Dear ImGui on one pyglet window: its contexts (imgui, and implot for the statistics
panel's plot), the fonts, the style, pyglet's input fed to it (imgui-bundle's PygletMixin)
and imgui-bundle's compiled OpenGL 3 renderer.

    g = ImguiWindow(window, headless)
    g.new_frame(font_scale) ... panels ... g.render(ctx, fb_size)
    g.shutdown()
"""

from __future__ import annotations

from pathlib import Path

import imgui_bundle
from imgui_bundle import imgui, implot

BASE_FONT_SIZE = 16.0


def load_fonts(io) -> tuple[object | None, object | None]:
    """Roboto for the text (the math font merged in for what it lacks) and Inconsolata for
    code; None for a font imgui-bundle does not ship."""
    fonts = Path(imgui_bundle.__file__).parent / "assets" / "fonts"
    font = mono = None
    regular = fonts / "Roboto" / "Roboto-Regular.ttf"
    if regular.exists():
        font = io.fonts.add_font_from_file_ttf(str(regular), BASE_FONT_SIZE)
        # Roboto has no ⊗, ‖, ≤, Σ...: the math font fills in what it lacks (a variant's
        # label, the inspector's "a_glob ⊗ m_amb" showed a missing-glyph box)
        math = fonts / "latex" / "latinmodern-math.otf"
        if math.exists():
            merge = imgui.ImFontConfig()
            merge.merge_mode = True
            io.fonts.add_font_from_file_ttf(str(math), BASE_FONT_SIZE, merge)
    path = fonts / "Inconsolata-Medium.ttf"
    if path.exists():
        mono = io.fonts.add_font_from_file_ttf(str(path), BASE_FONT_SIZE)
    return font, mono


class ImguiWindow:
    def __init__(self, window, headless: bool):
        # imgui-bundle's pyglet backend imports PyOpenGL, which binds EGL or GLX on import:
        # only once the viewer has chosen (and set PYOPENGL_PLATFORM for headless)
        from imgui_bundle.python_backends.pyglet_backend import (  # noqa: PLC0415
            PygletMixin,
        )

        self.imgui_ctx = imgui.create_context()
        self.implot_ctx = implot.create_context()  # the statistics panel's frame-time plot
        io = imgui.get_io()
        io.set_ini_filename("")  # a fixed layout: nothing to remember between runs
        self.font, self.mono = load_fonts(io)
        imgui.style_colors_dark()
        style = imgui.get_style()
        # The windows tile the screen without overlapping, so the clear colour can be their
        # background: on llvmpipe each full-screen window background costs milliseconds of
        # blending per frame, and imgui draws none for a transparent one. Popups, menus and
        # tooltips keep theirs (PopupBg).
        bg = style.color_(imgui.Col_.window_bg)
        self.clear_color = (bg.x * bg.w, bg.y * bg.w, bg.z * bg.w, 1.0)
        style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(0.0, 0.0, 0.0, 0.0))
        style.window_rounding = 0.0
        style.frame_rounding = 2.0

        class _Inputs(PygletMixin):
            pass

        self.inputs = _Inputs()
        self.inputs._set_pixel_ratio(window)
        if not headless:
            self.inputs._init_clipboard(window)
        self.inputs._attach_callbacks(window)
        imgui.backends.opengl3_init("#version 330")

    def make_current(self) -> None:
        """Another imgui user (a test, a second viewer) may have switched the contexts."""
        imgui.set_current_context(self.imgui_ctx)
        implot.set_current_context(self.implot_ctx)

    def new_frame(self, font_scale: float) -> None:
        imgui.get_style().font_scale_main = font_scale
        self.inputs.process_inputs()
        imgui.backends.opengl3_new_frame()
        imgui.new_frame()
        if self.font is not None:
            imgui.push_font(self.font, 0.0)

    def end_frame(self) -> None:
        """The panels are built: what they made, ready to draw."""
        if self.font is not None:
            imgui.pop_font()
        imgui.render()

    def draw(self, ctx, fb_size: tuple[int, int]) -> None:
        """Clear the window and draw the frame's command lists into it."""
        ctx.screen.use()
        ctx.viewport = (0, 0, *fb_size)
        ctx.clear(*self.clear_color)
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())

    def shutdown(self) -> None:
        imgui.backends.opengl3_shutdown()
        implot.destroy_context(self.implot_ctx)
        imgui.destroy_context(self.imgui_ctx)
