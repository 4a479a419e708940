#!/usr/bin/env bash
# Run a command with an X server of its own (Xvfb on a display number it picks itself, so
# no clash with one already running), as a student's desktop has one:
#
#     scripts/with_xvfb.sh .venv/bin/python -m app render 02 -o out.png --renderer gpu
#
# The server ends with the command; the command's exit status is this script's.
set -euo pipefail
if [[ $# == 0 ]]; then
    echo "usage: $0 COMMAND [ARG...]" >&2
    exit 2
fi
if ! command -v Xvfb >/dev/null; then
    echo "with_xvfb.sh: Xvfb is not installed (apt-get install xvfb)" >&2
    exit 2
fi
exec {fd}<> <(:)  # a pipe Xvfb writes its display number into
Xvfb -displayfd "$fd" -screen 0 1920x1080x24 -noreset -nolisten tcp >/dev/null 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null; wait "$server" 2>/dev/null || true' EXIT
read -r -t 30 -u "$fd" number || { echo "with_xvfb.sh: Xvfb did not start" >&2; exit 1; }
export DISPLAY=":$number"
"$@"
