"""pyglet 2.1's file-drop target on X11 (its XlibWindow), mended where a drag source that
follows the XDND specification (freedesktop.org/wiki/Specifications/XDND) breaks it:

- XdndEnter: a source offering at most three types puts them in the message itself (bit 0
  of data.l[1] clear). pyglet then adds 2 to the ctypes array of the message (TypeError:
  the viewer died with a traceback on such a drop) and would XFree the message's memory.
  The same method also fails on other sources: pyglet issue #1010, open since 2023.
- The data never arrived: the target asks the source for it (XConvertSelection) and the
  answer is a SelectionNotify event, which `Window.dispatch_events` never takes from the
  queue (it takes the window's masked events and ClientMessage; only pyglet.app's loop,
  which the viewer does not use, reads every event). Dropped files were never opened.
  `dispatch_events` now also dispatches the window's SelectionNotify events.
- XdndFinished went to the root window with the source's id in it, so the source never
  heard that the drop was taken. It goes to the source, naming the target window.

`mend()` patches the class once, before a window is made: pyglet binds its X event
handlers to each window when it is created. tests/ui/xdnd.py is the drag source that the
real-window test drops files with.
"""

from __future__ import annotations

from ctypes import POINTER, byref, c_ulong, cast, create_string_buffer, memmove

XA_ATOM = 4  # X11/Xatom.h


def _drag_enter(self, ev) -> None:
    from pyglet.libs.x11 import xlib  # noqa: PLC0415

    data = ev.xclient.data.l
    self._xdnd_source = data[0]
    self._xdnd_version = data[1] >> 24
    self._xdnd_format = None
    if self._xdnd_version > 5:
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
    from pyglet.libs.x11 import xlib  # noqa: PLC0415

    sel = ev.xselection
    if sel.property == 0 or sel.selection != self._xdnd_atoms["XdndSelection"] \
            or not self._xdnd_format:
        return
    data, count, _ = self.get_single_property(sel.requestor, sel.property, sel.target)
    buffer = create_string_buffer(count)
    memmove(buffer, data, count)
    if data:
        xlib.XFree(data)
    paths = self.parse_filenames(buffer.value.decode())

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


def _dispatch_events(self, _original) -> None:
    from pyglet.libs.x11 import xlib  # noqa: PLC0415

    _original(self)
    event = xlib.XEvent()
    while self._window and xlib.XCheckTypedWindowEvent(
            self._x_display, self._window, xlib.SelectionNotify, byref(event)):
        self._allow_dispatch_event = True  # as during pyglet's own dispatch
        try:
            self.dispatch_platform_event(event)
        finally:
            self._allow_dispatch_event = False


def mend() -> None:
    """Patch pyglet's X11 window class (no-op elsewhere, or when already done)."""
    try:
        from pyglet.window.xlib import XlibWindow  # noqa: PLC0415
    except ImportError:  # another platform, or headless
        return
    if getattr(XlibWindow, "_argitasuna_xdnd", False):
        return
    original = XlibWindow._event_selection_notification
    _selection_notify._platform_event_data = original._platform_event_data
    dispatch = XlibWindow.dispatch_events
    XlibWindow.dispatch_events = lambda self: _dispatch_events(self, dispatch)
    XlibWindow._event_drag_enter = _drag_enter
    XlibWindow._event_selection_notification = _selection_notify
    XlibWindow._argitasuna_xdnd = True
