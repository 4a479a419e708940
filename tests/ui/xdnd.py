"""A drag source on an X connection of its own: what a file manager does when files are
dropped on a window (the XDND protocol, https://freedesktop.org/wiki/Specifications/XDND).
Xvfb has no file manager, and xdotool cannot drag files, so the real-window test drops with
this. It runs in the viewer's process but talks to it only through the X server:

    source = XdndSource()
    source.drop(window_id, ["/tmp/x.obj"], x, y, pump=lambda: app.step(force=True))
    source.close()

The steps, as the specification orders them: the source owns the XdndSelection, sends
XdndEnter (it offers text/uri-list), XdndPosition (the pointer, in root coordinates), waits
for the target's XdndStatus, sends XdndDrop, and answers the target's SelectionRequest with
the files' URIs. `pump` runs the target's event loop between the steps."""

from __future__ import annotations

import time
import urllib.parse
from ctypes import POINTER, byref, c_int, c_ubyte, c_ulong, cast, create_string_buffer

from pyglet.libs.x11 import xlib

XDND_VERSION = 5
XA_ATOM = 4  # X11/Xatom.h
ATOMS = ("XdndAware", "XdndEnter", "XdndPosition", "XdndStatus", "XdndDrop", "XdndFinished",
         "XdndSelection", "XdndActionCopy", "XdndTypeList", "text/uri-list")


class XdndError(RuntimeError):
    """The target did not take part: not XDND-aware, no XdndStatus, no SelectionRequest."""


class XdndSource:
    def __init__(self) -> None:
        self.display = xlib.XOpenDisplay(None)
        if not self.display:
            raise XdndError("cannot open the X display")
        self.root = xlib.XDefaultRootWindow(self.display)
        self.window = xlib.XCreateSimpleWindow(self.display, self.root, 0, 0, 1, 1, 0, 0, 0)
        self.atom = {n: xlib.XInternAtom(self.display, n.encode(), False) for n in ATOMS}

    def close(self) -> None:
        xlib.XDestroyWindow(self.display, self.window)
        xlib.XCloseDisplay(self.display)

    def aware_version(self, target: int) -> int | None:
        """The XdndAware version the target window announces, None when it has none."""
        kind, fmt, count, after = xlib.Atom(), c_int(), c_ulong(), c_ulong()
        data = POINTER(c_ubyte)()
        xlib.XGetWindowProperty(self.display, target, self.atom["XdndAware"], 0, 1, False,
                                XA_ATOM, byref(kind), byref(fmt), byref(count),
                                byref(after), byref(data))
        if not count.value:
            return None
        version = cast(data, POINTER(c_ulong))[0]
        xlib.XFree(data)
        return int(version)

    def _send(self, target: int, message: str, *values: int) -> None:
        event = xlib.XEvent()
        event.xclient.type = xlib.ClientMessage
        event.xclient.window = target
        event.xclient.message_type = self.atom[message]
        event.xclient.format = 32
        for i, v in enumerate(values):
            event.xclient.data.l[i] = v
        xlib.XSendEvent(self.display, target, False, xlib.NoEventMask, byref(event))
        xlib.XFlush(self.display)

    def _events(self):
        while xlib.XPending(self.display):
            event = xlib.XEvent()
            xlib.XNextEvent(self.display, byref(event))
            yield event

    def _until(self, found, pump, timeout: float, what: str):
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            pump()
            for event in self._events():
                got = found(event)
                if got is not None:
                    return got
            time.sleep(0.01)
        raise XdndError(f"the target sent no {what} within {timeout} s")

    def _serve(self, event, uris: bytes):
        """Answer a SelectionRequest for XdndSelection with the URIs; True when answered."""
        if event.type != xlib.SelectionRequest:
            return None
        req = event.xselectionrequest
        if req.selection != self.atom["XdndSelection"]:
            return None
        buffer = create_string_buffer(uris, len(uris))
        xlib.XChangeProperty(self.display, req.requestor, req.property, req.target, 8,
                             xlib.PropModeReplace, cast(buffer, POINTER(c_ubyte)), len(uris))
        notify = xlib.XEvent()
        notify.xselection.type = xlib.SelectionNotify
        notify.xselection.requestor = req.requestor
        notify.xselection.selection = req.selection
        notify.xselection.target = req.target
        notify.xselection.property = req.property
        notify.xselection.time = req.time
        xlib.XSendEvent(self.display, req.requestor, False, xlib.NoEventMask, byref(notify))
        xlib.XFlush(self.display)
        return True

    def drop(self, target: int, paths, x: int, y: int, pump, timeout: float = 10.0,
             types: int = 1) -> bool:
        """Drop `paths` at (x, y) of `target` (window coordinates, y down). True when the
        target accepted the drag in its XdndStatus, asked for the data and said it finished.
        `types`: how many types are offered (text/uri-list last); more than three go in the
        XdndTypeList property, as file managers offer them."""
        if self.aware_version(target) is None:
            raise XdndError("the window is not XdndAware: it does not take file drops")
        uris = "".join("file://" + urllib.parse.quote(str(p)) + "\r\n" for p in paths).encode()
        win = self.window
        xlib.XSetSelectionOwner(self.display, self.atom["XdndSelection"], win,
                                xlib.CurrentTime)
        offered = [xlib.XInternAtom(self.display, f"x-argitasuna/other-{k}".encode(), False)
                   for k in range(types - 1)] + [self.atom["text/uri-list"]]
        if len(offered) > 3:
            atoms = (c_ulong * len(offered))(*offered)
            xlib.XChangeProperty(self.display, win, self.atom["XdndTypeList"], XA_ATOM, 32,
                                 xlib.PropModeReplace, cast(atoms, POINTER(c_ubyte)),
                                 len(offered))
            self._send(target, "XdndEnter", win, (XDND_VERSION << 24) | 1)
        else:
            self._send(target, "XdndEnter", win, XDND_VERSION << 24, *offered)
        rx, ry, child = c_int(), c_int(), xlib.Window()
        xlib.XTranslateCoordinates(self.display, target, self.root, x, y, byref(rx),
                                   byref(ry), byref(child))
        self._send(target, "XdndPosition", win, 0, (rx.value << 16) | ry.value,
                   xlib.CurrentTime, self.atom["XdndActionCopy"])

        def status(event):
            if event.type == xlib.ClientMessage and \
                    event.xclient.message_type == self.atom["XdndStatus"]:
                return bool(event.xclient.data.l[1] & 1)
            return None

        accepted = self._until(status, pump, timeout, "XdndStatus")
        self._send(target, "XdndDrop", win, 0, xlib.CurrentTime)
        self._until(lambda e: self._serve(e, uris), pump, timeout, "SelectionRequest")

        def finished(event):
            if event.type == xlib.ClientMessage and \
                    event.xclient.message_type == self.atom["XdndFinished"]:
                return event.xclient.data.l[0] == target and bool(event.xclient.data.l[1] & 1)
            return None

        done = self._until(finished, pump, timeout, "XdndFinished")
        for _ in range(3):  # the target opens the files
            pump()
        return accepted and done
