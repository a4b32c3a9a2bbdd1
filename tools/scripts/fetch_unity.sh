#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# fetch_unity.sh DEST - put Unity (ThrowTheSwitch) 2.4.3 sources in DEST/src.
#
# Unity is in no package registry. Debian's *source* package of cJSON 1.7.15
# carries a copy under tests/unity/src/. We fetch that source package with a
# private apt configuration (our own deb-src list and state folders under
# DEST/.apt), so the machine's apt setup is never touched, and verify the
# upstream tarball against a pinned SHA-256 before using a byte of it.
# Users with their own Unity checkout skip all this: make UNITY_DIR=/path/to/Unity
set -euo pipefail

dest=$(realpath -m "${1:?usage: fetch_unity.sh DEST}")
pinned_sha256=5308fd4bd90cef7aa060558514de6a1a4a0819974a26e6ed13973c5f624c24b2
tarball=cjson_1.7.15.orig.tar.gz
mirror=${UNITY_DEBIAN_MIRROR:-http://deb.debian.org/debian}

if [ -f "$dest/src/unity.c" ] && [ -f "$dest/.verified" ]; then
    exit 0
fi
command -v apt-get >/dev/null || { echo "fetch_unity: apt-get not found; pass UNITY_DIR=/path/to/Unity instead" >&2; exit 1; }

work="$dest/.apt"
rm -rf "$work"
mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/dl" "$work/sources.list.d"
printf 'deb-src %s bookworm main\n' "$mirror" > "$work/sources.list"
opts=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=$work/sources.list.d"
      -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache" -o "APT::Sandbox::User=root")
apt-get "${opts[@]}" -qq update
(cd "$work/dl" && apt-get "${opts[@]}" -qq source --download-only cjson >/dev/null)

got=$(sha256sum "$work/dl/$tarball" | cut -d' ' -f1)
if [ "$got" != "$pinned_sha256" ]; then
    echo "fetch_unity: $tarball has SHA-256 $got, expected $pinned_sha256; refusing to use it" >&2
    exit 1
fi
tar -xzf "$work/dl/$tarball" -C "$work" cJSON-1.7.15/tests/unity/src
mkdir -p "$dest/src" "$dest/examples"
# cJSON's copy of unity_internals.h includes ../examples/unity_config.h; our
# Unity settings come from the command line (UNITY_DEFS in mk/00-unity.mk), so
# that file is an empty stub here and a user's upstream Unity works the same.
printf '/* Unity settings are passed with -D by the Makefile. */\n' > "$dest/examples/unity_config.h"
cp "$work"/cJSON-1.7.15/tests/unity/src/unity.c "$work"/cJSON-1.7.15/tests/unity/src/unity.h \
   "$work"/cJSON-1.7.15/tests/unity/src/unity_internals.h "$dest/src/"
rm -rf "$work"
echo "$pinned_sha256  $tarball (cJSON 1.7.15, Unity 2.4.3)" > "$dest/.verified"
echo "fetch_unity: Unity 2.4.3 in $dest/src (from Debian's cjson 1.7.15 source, SHA-256 verified)"
