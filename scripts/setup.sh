#!/usr/bin/env bash
# Everything Argitasuna needs on a fresh machine: a virtual environment with the package,
# and with --test what the tests need besides (pytest, hypothesis; Xvfb for the one test
# that opens a real window). Safe to run again: it only adds what is missing. Package
# versions come from constraints.txt (what the tests last passed with).
set -euo pipefail
cd "$(dirname "$0")/.."

want_tests=0
[[ "${1:-}" == "--test" ]] && want_tests=1

python=${PYTHON:-python3}
if [[ ! -x .venv/bin/python ]]; then
    "$python" -m venv .venv
fi
extras="report"
[[ $want_tests == 1 ]] && extras="test,report"
# The versions the tests passed with (constraints.txt); ARGITASUNA_NEWEST=1 lifts the pins
# to try the newest releases pyproject.toml allows.
pins=(-c constraints.txt)
[[ "${ARGITASUNA_NEWEST:-}" == 1 ]] && pins=()
.venv/bin/python -m pip install --quiet --disable-pip-version-check "${pins[@]}" -e ".[${extras}]"

# Xvfb for the real-window tests, xdotool to resize the window and press keys from outside
# as a window manager and a lecturer's clicker do (without it they drive pyglet directly),
# xclip to paste what the viewer copied, as another program does, openbox and wmctrl to
# maximise it as a window manager does.
if [[ $want_tests == 1 ]] && ! { command -v Xvfb && command -v xdotool && command -v xclip \
        && command -v openbox && command -v wmctrl; } >/dev/null 2>&1; then
    if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null 2>&1; then
        echo "setup: installing Xvfb, xdotool, xclip, openbox and wmctrl (for the real-window tests)"
        apt-get update -qq >/dev/null
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xvfb xdotool xclip openbox wmctrl \
            >/dev/null
    else
        echo "setup: Xvfb, xdotool, xclip, openbox or wmctrl is missing and cannot be installed here; the real-window tests will skip or drive pyglet directly" >&2
    fi
fi
