#!/usr/bin/env bash
# The set-up must refuse a missing, truncated or corrupted LAMMPS tarball with a
# clear message (and must not get as far as unpacking it).
set -u
SETUP=$(dirname "${BASH_SOURCE[0]}")/../cmake/setup.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
expect() {  # expect MESSAGE-REGEX FILE
  local out rc
  out=$(bash "$SETUP" verify "$2" 2>&1); rc=$?
  if [ "$rc" -eq 0 ] || ! grep -Eq "$1" <<<"$out"; then
    echo "FAIL: $2: rc=$rc, output: $out"; exit 1
  fi
  echo "ok: $out"
}
expect "not found" "$tmp/missing.tar.xz"
head -c 100000 /dev/urandom >"$tmp/truncated.tar.xz"
expect "has 100000 bytes, expected 132367436" "$tmp/truncated.tar.xz"
truncate -s 132367436 "$tmp/corrupted.tar.xz"
expect "sha256 .*expected 3671165b" "$tmp/corrupted.tar.xz"
