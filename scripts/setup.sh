#!/usr/bin/env bash
# Set up a development checkout of groundplan: system libraries, .venv, and an
# editable install with the test and ray extras (CI runs the Ray backend's
# test). Idempotent; a no-op in about a second
# once done (the pip steps are skipped while the stamp file is newer than
# pyproject.toml). A full install takes about 80 s.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT="$(pwd)"
VENV="$ROOT/.venv"
STAMP="$VENV/.groundplan-installed"

log() { printf 'setup: %s\n' "$*" >&2; }

# --- system packages ------------------------------------------------------
# libusb-1.0-0: a shared library that some wheels (open3d) load at import.
# mona: the LTLf-to-DFA back end of ltlf2dfa, the tests' independent LTLf check.
# chromium: headless screenshots of Meshcat pages (tests/systems/test_meshcat_browser.py).
apt_packages=(libusb-1.0-0 mona chromium)
missing=()
for pkg in "${apt_packages[@]}"; do
    if ! dpkg -s "$pkg" >/dev/null 2>&1; then
        missing+=("$pkg")
    fi
done
if ((${#missing[@]})); then
    SUDO=""
    if [[ "$(id -u)" -ne 0 ]]; then
        SUDO="sudo"
    fi
    export DEBIAN_FRONTEND=noninteractive
    log "installing ${missing[*]} with apt-get"
    if ! $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; then
        # The package lists may be missing or stale on a fresh machine.
        $SUDO apt-get update
        $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
    fi
fi

# --- virtual environment --------------------------------------------------
PYTHON="${PYTHON:-$(command -v python3.11 || command -v python3)}"
venv_ok() {
    [[ -x "$VENV/bin/python" ]] &&
        "$VENV/bin/python" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null
}
if ! venv_ok; then
    "$PYTHON" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || {
        log "need Python 3.11, got $("$PYTHON" --version 2>&1) at $PYTHON (set PYTHON=...)"
        exit 1
    }
    log "creating $VENV with $("$PYTHON" --version 2>&1)"
    rm -rf "$VENV"
    "$PYTHON" -m venv "$VENV"
    rm -f "$STAMP"
fi

# --- Python packages ------------------------------------------------------
if [[ -f "$STAMP" && "$STAMP" -nt "$ROOT/pyproject.toml" ]]; then
    exit 0
fi

PIP=("$VENV/bin/python" -m pip)
log "upgrading pip"
"${PIP[@]}" install --quiet --upgrade pip
# torch first and on its own: 2.13.0 is the CPU wheel on local disk; letting
# the resolver choose (any other release) would pull a multi-GB CUDA build.
log "installing torch==2.13.0"
"${PIP[@]}" install --quiet torch==2.13.0
log "installing groundplan (editable) with the test and ray extras"
"${PIP[@]}" install --quiet -e "$ROOT[test,ray]" torch==2.13.0
touch "$STAMP"
log "done"
