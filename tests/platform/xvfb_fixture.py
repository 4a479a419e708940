"""`xvfb_display` for tests/ui/test_xvfb.py where tests/ui's conftest cannot be loaded: the
no-EGL pass of .ci/run runs it with --noconftest (that conftest makes pyglet headless, which
is EGL) and `-p tests.platform.xvfb_fixture`. The same fixture as the conftest's."""

from __future__ import annotations

import pytest

from .helpers import xvfb


@pytest.fixture(scope="module")
def xvfb_display():
    with xvfb() as display:
        yield display
