#!/usr/bin/env bash
# Run a command as on a machine without EGL (what macOS and most Windows machines are):
#
#     sudo scripts/no_egl.sh .venv/bin/python -m app render 02 -o out.png --renderer gpu
#
# Every libEGL the dynamic loader could take (glvnd's libEGL.so.1 and its vendor library,
# Mesa's libEGL_mesa.so.0) is hidden behind an empty file, bind-mounted in a mount namespace
# of the command's own (`unshare -m`): nothing outside it sees a change. Needs root (CI runs
# as root). Before the command it checks that libEGL.so.1 really cannot be loaded, so a run
# that proves nothing fails instead.
set -euo pipefail
if [[ $# == 0 ]]; then
    echo "usage: $0 COMMAND [ARG...]" >&2
    exit 2
fi
if [[ $(id -u) != 0 ]] || ! command -v unshare >/dev/null; then
    echo "no_egl.sh: needs root and unshare (util-linux) to hide libEGL" >&2
    exit 2
fi
if [[ -z "${ARGITASUNA_NO_EGL_INNER:-}" ]]; then
    exec env ARGITASUNA_NO_EGL_INNER=1 unshare -m --propagation private "$0" "$@"
fi
unset ARGITASUNA_NO_EGL_INNER

# The files themselves (a bind mount over a symbolic link lands on its target): what the
# loader's cache names, and any other copy in the usual library folders or on
# LD_LIBRARY_PATH.
libs=$( { ldconfig -p | sed -n 's/^[[:space:]]*libEGL[^ ]* (.*) => //p'
          IFS=: read -ra extra <<< "${LD_LIBRARY_PATH:-}"
          find /lib /usr/lib /usr/local/lib /opt "${extra[@]}" -xdev \
               -name 'libEGL*.so*' \( -type f -o -type l \) 2>/dev/null || true
        } | xargs -r -n1 readlink -f | sort -u)
empty=$(mktemp /tmp/argitasuna-no-egl.XXXXXX)
for lib in $libs; do
    mount --bind "$empty" "$lib"
done
python=${PYTHON:-python3}
if "$python" -c 'import ctypes; ctypes.CDLL("libEGL.so.1")' 2>/dev/null; then
    echo "no_egl.sh: libEGL.so.1 still loads after hiding: $libs" >&2
    exit 1
fi
echo "no_egl.sh: hidden $(echo $libs | wc -w) libraries: $(echo $libs)" >&2
"$@"
status=$?
rm -f "$empty"
exit $status
