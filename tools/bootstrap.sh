#!/usr/bin/env bash
# Installs what cablemgr needs to build and test: Debian packages and a pinned
# Python venv in .venv. Idempotent; when nothing is missing it only looks.
set -euo pipefail
cd "$(dirname "$0")/.."

log=$(mktemp /tmp/cablemgr-bootstrap.XXXXXX)
trap 'rm -f "$log"' EXIT
fail() {
    echo "bootstrap: $1" >&2
    [ -s "$log" ] && { echo "---- last lines of the installer's output ----" >&2; tail -n 15 "$log" >&2; }
    exit 1
}

mapfile -t pkgs < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' tools/apt-packages.txt)
missing=()
for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
    command -v apt-get >/dev/null || fail "apt-get not found: install by hand: ${missing[*]}"
    sudo=
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || fail "not root and no sudo: install by hand: ${missing[*]}"
        sudo=sudo
    fi
    echo "bootstrap: installing Debian packages: ${missing[*]}"
    $sudo apt-get update -q >"$log" 2>&1 || fail "apt-get update failed (network or sources.list?)"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >"$log" 2>&1 \
        || fail "cannot install Debian packages: ${missing[*]}"
fi

req_hash=$(sha256sum tools/requirements.txt | cut -c1-16)
if [ ! -x .venv/bin/python ] || [ "$(cat .venv/.requirements-hash 2>/dev/null)" != "$req_hash" ]; then
    echo "bootstrap: creating .venv from tools/requirements.txt"
    /usr/bin/python3 -m venv .venv >"$log" 2>&1 || fail "python3 -m venv failed (is python3-venv installed?)"
    .venv/bin/pip install -q --disable-pip-version-check -r tools/requirements.txt >"$log" 2>&1 \
        || fail "pip could not install tools/requirements.txt"
    echo "$req_hash" >.venv/.requirements-hash
fi
