"""The cpu reference in a process of its own (the viewer's coarse frames while orbiting):
the same frame as in this process, errors named, restarted when it died, and no child
outliving its renderer."""

from __future__ import annotations

import gc
import os
import signal

import numpy as np
import pytest

from app.core.lesson import load_lesson
from app.cpu.pipeline import CpuRenderer
from app.cpu.worker import ProcessCpuRenderer
from app.process_worker import WorkerError
from app.resources import lessons_dir
from tests.processes import alive


@pytest.fixture(scope="module")
def scene():
    return load_lesson(sorted(lessons_dir().glob("02-*.toml"))[0]).scene


def test_the_process_gives_the_same_frame_as_this_process(scene):
    remote = ProcessCpuRenderer()
    try:
        assert remote.pid != os.getpid()
        for size in ((64, 48), (33, 17)):
            mine, theirs = CpuRenderer().render(scene, size), remote.render(scene, size)
            assert np.array_equal(mine.rgba8, theirs.rgba8)
            assert np.array_equal(mine.depth, theirs.depth)
            assert np.array_equal(mine.info["triangle_ids"], theirs.info["triangle_ids"])
    finally:
        remote.close()


def test_the_process_ends_with_close_or_with_its_renderer(scene):
    closed = ProcessCpuRenderer()
    pid = closed.pid
    closed.render(scene, (8, 8))
    closed.close()
    assert not alive(pid)

    dropped = ProcessCpuRenderer()
    pid = dropped.pid
    del dropped
    gc.collect()
    assert not alive(pid)


def test_an_error_comes_back_named_and_a_dead_process_is_replaced(scene):
    remote = ProcessCpuRenderer()
    try:
        with pytest.raises(WorkerError, match="ValueError|TypeError"):
            remote.render(scene, (-4, 8))
        assert remote.render(scene, (8, 8)).rgba8.shape == (8, 8, 4)  # it kept serving
        first = remote.pid
        os.kill(first, signal.SIGKILL)  # the render below finds it dead, or dying
        assert remote.render(scene, (8, 8)).rgba8.shape == (8, 8, 4)
        assert remote.pid != first and not alive(first)
    finally:
        remote.close()
