"""pyglet 2.1's X11 selections, mended: the file-drop target (XDND,
freedesktop.org/wiki/Specifications/XDND) and the clipboard, which both answer another
program through X selection events. Each was broken where the viewer meets it:

- The events never arrived. The answer to our request for a drop's data is a SelectionNotify
  event, and a program pasting what we copied asks with SelectionRequest; both are sent to the
  window unmasked, and `Window.dispatch_events`, which the viewer's own frame loop calls,
  takes only the window's masked events and ClientMessage (pyglet.app's loop, which the viewer
  does not use, reads every event). So dropped files were never opened and a paste elsewhere
  of what the viewer copied waited for nothing. `dispatch_events` now also dispatches the
  window's SelectionNotify, SelectionRequest and SelectionClear events.
- XdndEnter: a source offering at most three types puts them in the message itself (bit 0
  of data.l[1] clear). pyglet then adds 2 to the ctypes array of the message (TypeError:
  the viewer died with a traceback on such a drop) and would XFree the message's memory.
  The same method also fails on other sources: pyglet issue #1010, open since 2023.
- XdndFinished went to the root window with the source's id in it, so the source never
  heard that the drop was taken. It goes to the source, naming the target window.
- A paste got the copied text cut short by one byte per non-ASCII character (its length was
  counted in characters, written in UTF-8 bytes): "I = 0.392 ÷ x" arrived without its "x".
- pyglet offers text only. `offer_png(window, data)` puts a picture on the clipboard (the
  views, "Copy picture", for slides): TARGETS then names image/png, and a paste gets the PNG.

`mend()` patches the class once, before a window is made: pyglet binds its X event handlers
to each window when it is created. It does nothing unless pyglet's window class is its X11
one (`pyglet.window.xlib`): not headless, not on Windows or macOS. tests/ui/xdnd.py is the
drag source that the real-window test drops files with; the same test pastes with xclip
where it is installed.
"""

from __future__ import annotations

from ctypes import POINTER, byref, c_ubyte, c_ulong, cast, create_string_buffer, memmove

XA_ATOM = 4  # X11/Xatom.h
XDND_VERSION = 5  # the newest version pyglet's target speaks


def _drag_enter(self, ev) -> None:
    from pyglet.libs.x11 import xlib  # noqa: PLC0415  (pyglet's X11 library: X only)

    data = ev.xclient.data.l
    self._xdnd_source = data[0]
    self._xdnd_version = data[1] >> 24
    self._xdnd_format = None
    if self._xdnd_version > XDND_VERSION:
        return
    if data[1] & 1:  # more than three types: the source's XdndTypeList property has them
        listed, count, _ = self.get_single_property(
            self._xdnd_source, self._xdnd_atoms["XdndTypeList"], XA_ATOM)
        atoms = cast(listed, POINTER(c_ulong))
        types = [atoms[i] for i in range(count)] if listed else []
        if listed:
            xlib.XFree(listed)
    else:
        types = list(data[2:5])
    if self._xdnd_atoms["text/uri-list"] in types:
        self._xdnd_format = self._xdnd_atoms["text/uri-list"]


def _selection_notify(self, ev) -> None:
    from pyglet.libs.x11 import xlib  # noqa: PLC0415  (pyglet's X11 library: X only)

    sel = ev.xselection
    if sel.property == 0 or sel.selection != self._xdnd_atoms["XdndSelection"] \
            or not self._xdnd_format:
        return
    data, count, _ = self.get_single_property(sel.requestor, sel.property, sel.target)
    buffer = create_string_buffer(count)
    memmove(buffer, data, count)
    if data:
        xlib.XFree(data)
    # a name that is not UTF-8 becomes a path that does not exist: the viewer says so
    paths = self.parse_filenames(buffer.value.decode("utf-8", "replace"))

    done = xlib.XEvent()
    done.xclient.type = xlib.ClientMessage
    done.xclient.message_type = self._xdnd_atoms["XdndFinished"]
    done.xclient.window = self._xdnd_source
    done.xclient.format = 32
    done.xclient.data.l[0] = self._window
    done.xclient.data.l[1] = 1  # accepted
    done.xclient.data.l[2] = self._xdnd_atoms["XdndActionCopy"]
    xlib.XSendEvent(self._x_display, self._xdnd_source, False, xlib.NoEventMask, byref(done))
    xlib.XFlush(self._x_display)
    self.dispatch_event("on_file_drop", self._xdnd_position[0],
                        self._height - self._xdnd_position[1], paths)


def _selection_request(self, ev) -> None:
    """Another program asks for the clipboard we own: its targets, or its UTF-8 text."""
    from pyglet.libs.x11 import xlib  # noqa: PLC0415  (pyglet's X11 library: X only)

    req = ev.xselectionrequest
    reply = xlib.XEvent()
    reply.xselection.type = xlib.SelectionNotify
    reply.xselection.display = req.display
    reply.xselection.requestor = req.requestor
    reply.xselection.selection = req.selection
    reply.xselection.time = req.time
    reply.xselection.target = reply.xselection.property = 0  # refused, unless below
    text = self._clipboard_str
    png = getattr(self, "_argitasuna_png", None)
    png_atom = xlib.XInternAtom(self._x_display, b"image/png", False)
    ours = (req.selection == self._clipboard_atom and (text is not None or png is not None)
            and xlib.XGetSelectionOwner(self._x_display, self._clipboard_atom) == self._window)
    if ours and req.target == self._target_atom:
        atoms = (c_ulong * 2)(self._target_atom, png_atom if png else self._utf8_atom)
        xlib.XChangeProperty(self._x_display, req.requestor, req.property, XA_ATOM, 32,
                             xlib.PropModeReplace, cast(atoms, POINTER(c_ubyte)), 2)
        reply.xselection.target, reply.xselection.property = req.target, req.property
    elif ours and png is not None and req.target == png_atom:
        xlib.XChangeProperty(self._x_display, req.requestor, req.property, png_atom, 8,
                             xlib.PropModeReplace, (c_ubyte * len(png)).from_buffer_copy(png),
                             len(png))
        reply.xselection.target, reply.xselection.property = req.target, req.property
    elif ours and png is None and req.target == self._utf8_atom:
        data = text.encode("utf-8")
        xlib.XChangeProperty(self._x_display, req.requestor, req.property, req.target, 8,
                             xlib.PropModeReplace, (c_ubyte * len(data)).from_buffer_copy(data),
                             len(data))
        reply.xselection.target, reply.xselection.property = req.target, req.property
    xlib.XSendEvent(self._x_display, req.requestor, False, xlib.NoEventMask, byref(reply))
    xlib.XFlush(self._x_display)


def _dispatch_events(self, _original) -> None:
    from pyglet.libs.x11 import xlib  # noqa: PLC0415  (pyglet's X11 library: X only)

    _original(self)
    event = xlib.XEvent()
    for kind in (xlib.SelectionNotify, xlib.SelectionRequest, xlib.SelectionClear):
        while self._window and xlib.XCheckTypedWindowEvent(
                self._x_display, self._window, kind, byref(event)):
            self._allow_dispatch_event = True  # as during pyglet's own dispatch
            try:
                self.dispatch_platform_event(event)
            finally:
                self._allow_dispatch_event = False


def offer_png(window, data: bytes) -> bool:
    """The clipboard holds the picture `data` (PNG bytes) from now on; False when the window
    could not take the clipboard (or is no X window)."""
    if not hasattr(window, "_clipboard_atom"):  # no X window: pyglet's X11 stays unloaded
        return False
    from pyglet.libs.x11 import xlib  # noqa: PLC0415  (an X window's: X only)

    xlib.XSetSelectionOwner(window._x_display, window._clipboard_atom, window._window,
                            xlib.CurrentTime)
    if xlib.XGetSelectionOwner(window._x_display, window._clipboard_atom) != window._window:
        return False
    window._argitasuna_png = bytes(data)
    window._clipboard_str = ""  # ours: pyglet's own paste must not ask the X server
    xlib.XFlush(window._x_display)
    return True


def offer_text(window, text: str) -> None:
    """Text on the clipboard (pyglet's own), and no picture any more."""
    window._argitasuna_png = None
    window.set_clipboard_text(text)


def mend() -> None:
    """Patch pyglet's X11 window class, once, and only where pyglet chose it: its xlib window
    (Linux and the BSDs under X). Headless (EGL), Windows (win32) and macOS (cocoa) windows
    are left alone, and pyglet's X11 module is not even imported there."""
    import pyglet.window  # noqa: PLC0415  (the window system pyglet chose for this process)

    XlibWindow = pyglet.window.Window  # the class, named as pyglet names it
    if XlibWindow.__module__ != "pyglet.window.xlib":
        return
    if getattr(XlibWindow, "_argitasuna_selections", False):
        return
    for name, mended in (("_event_selection_notification", _selection_notify),
                         ("_event_selection_request", _selection_request)):
        # the X event type pyglet's decorator gave the method it replaces
        mended._platform_event_data = getattr(XlibWindow, name)._platform_event_data
        setattr(XlibWindow, name, mended)
    dispatch = XlibWindow.dispatch_events
    XlibWindow.dispatch_events = lambda self: _dispatch_events(self, dispatch)
    XlibWindow._event_drag_enter = _drag_enter
    XlibWindow._argitasuna_selections = True
