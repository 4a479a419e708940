"""What every fixed-function context has besides its window system: a framebuffer object
(RGBA8 colour, 24-bit depth) of any size to draw into, and what the driver says it is.

Imported by `egl.py` and `window.py` only, after each has chosen PyOpenGL's platform: the
`from OpenGL import GL` below binds PyOpenGL to it for the process (PyOpenGL 3.1).
"""

from __future__ import annotations

from OpenGL import GL

from .binding import ContextError


class Offscreen:
    """The framebuffer part of a context: `current()` comes from the subclass."""

    size: tuple[int, int] | None = None
    _fbo = _color = _depth = None

    def _read_info(self) -> None:
        """The driver's version, renderer and extensions (call while current); refuses a
        context without the fixed function (a core profile)."""
        self.version = GL.glGetString(GL.GL_VERSION).decode()
        self.renderer = GL.glGetString(GL.GL_RENDERER).decode()
        self.extensions = set(GL.glGetString(GL.GL_EXTENSIONS).decode().split())
        # a compatibility profile, or a version from before profiles (macOS's legacy 2.1)
        if "Compatibility" not in self.version and not self.version.startswith(
                ("1.", "2.", "3.0")):
            raise ContextError(f"not a compatibility profile: {self.version}")

    def framebuffer(self, size: tuple[int, int]) -> None:
        """Bind an RGBA8 + DEPTH_COMPONENT24 framebuffer of `size` (call while current)."""
        if self.size != size:
            self._delete_framebuffer()
            w, h = size
            self._color, self._depth = (int(r) for r in GL.glGenRenderbuffers(2))
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self._color)
            GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, GL.GL_RGBA8, w, h)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self._depth)
            GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, GL.GL_DEPTH_COMPONENT24, w, h)
            self._fbo = int(GL.glGenFramebuffers(1))
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._fbo)
            GL.glFramebufferRenderbuffer(
                GL.GL_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0, GL.GL_RENDERBUFFER, self._color
            )
            GL.glFramebufferRenderbuffer(
                GL.GL_FRAMEBUFFER, GL.GL_DEPTH_ATTACHMENT, GL.GL_RENDERBUFFER, self._depth
            )
            status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
            if status != GL.GL_FRAMEBUFFER_COMPLETE:
                raise ContextError(f"framebuffer {w}x{h} incomplete: 0x{int(status):04x}")
            self.size = size
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._fbo)
        GL.glReadBuffer(GL.GL_COLOR_ATTACHMENT0)
        GL.glDrawBuffer(GL.GL_COLOR_ATTACHMENT0)

    def _delete_framebuffer(self) -> None:
        if self._fbo is not None:
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
            GL.glDeleteFramebuffers(1, [self._fbo])
            GL.glDeleteRenderbuffers(2, [self._color, self._depth])
        self._fbo = self._color = self._depth = None
        self.size = None

    def describe(self) -> str:
        """ "EGL: 4.5 (Compatibility Profile) Mesa 22.3.6, llvmpipe (...)" (--verbose)."""
        chosen = getattr(self, "chosen", None)
        label = chosen.label if chosen is not None else self.label
        after = chosen.after() if chosen is not None else ""
        return f"{label}: {self.version}, {self.renderer}{after}"
