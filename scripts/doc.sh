#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the user and reference manual (Doxygen, doc/Non_local_point_set_surface_3/Doxyfile)
# into build/doc/html; open build/doc/html/index.html. Installs doxygen if missing (Debian 12,
# as root). Fails if Doxygen warns (undocumented public names, broken references), except for
# the warnings listed in doc/Non_local_point_set_surface_3/tolerated_warnings.txt.
#   scripts/doc.sh                 into build/doc
#   scripts/doc.sh --output DIR    into DIR (the ctest doc_build uses <build dir>/doc)
# The doxygen program is $DOXYGEN if set, else doxygen from PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
OUT=build/doc
while [ $# -gt 0 ]; do
  case "$1" in
    --output) [ $# -ge 2 ] || { echo "scripts/doc.sh: --output needs a directory" >&2; exit 2; }; OUT=$2; shift ;;
    -h|--help) sed -n 3,9p "$0"; exit 0 ;;
    *) echo "scripts/doc.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

DOXYGEN=${DOXYGEN:-doxygen}
if ! command -v "$DOXYGEN" >/dev/null 2>&1; then
  if dpkg -s doxygen >/dev/null 2>&1; then
    echo "scripts/doc.sh: doxygen is installed but $DOXYGEN is not on PATH" >&2
    exit 1
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "scripts/doc.sh: doxygen is missing and not root: install it with apt-get install doxygen" >&2
    exit 1
  fi
  echo "scripts/doc.sh: installing doxygen"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || { echo "scripts/doc.sh: apt-get update failed" >&2; exit 1; }
  apt-get install -y -qq doxygen >/dev/null || { echo "scripts/doc.sh: apt-get install failed" >&2; exit 1; }
  DOXYGEN=doxygen
fi

mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
LOG="$OUT/doxygen_warnings.log"
rm -rf "$OUT/html" "$LOG"
NLPSS_DOC_OUTPUT="$OUT" "$DOXYGEN" doc/Non_local_point_set_surface_3/Doxyfile
[ -f "$OUT/html/index.html" ] || { echo "scripts/doc.sh: doxygen wrote no $OUT/html/index.html" >&2; exit 1; }

# One line a warning (continuation lines joined), without the checkout's path and the line
# numbers (these move with every edit), so that warnings compare with the tolerated list.
TOLERATED=doc/Non_local_point_set_surface_3/tolerated_warnings.txt
NORMALIZED="$OUT/doxygen_warnings.normalized"
sed -E "s|^$ROOT/||; s|^([^ :][^:]*):[0-9]+: |\1: |" "$LOG" |
  awk '/^[[:space:]]/ { sub(/^[[:space:]]+/, ""); line = line " " $0; next }
       { if (NR > 1) print line; line = $0 }
       END { if (NR > 0) print line }' > "$NORMALIZED"
ALLOWED=$(grep -v -e '^#' -e '^$' "$TOLERATED" || true)
if [ -n "$ALLOWED" ]; then
  new=$(grep -v -x -F -e "$ALLOWED" "$NORMALIZED" || true)
  tolerated=$(grep -c -x -F -e "$ALLOWED" "$NORMALIZED" || true)
  stale=$(printf '%s\n' "$ALLOWED" | grep -v -x -F -f "$NORMALIZED" || true)
else
  new=$(cat "$NORMALIZED")
  tolerated=0
  stale=
fi
if [ -n "$stale" ]; then
  echo "scripts/doc.sh: no longer warned about, remove from $TOLERATED:"
  printf '%s\n' "$stale" | sed 's/^/  /'
fi
if [ -n "$new" ]; then
  echo "scripts/doc.sh: Doxygen warnings (fix them; log: $LOG):" >&2
  printf '%s\n' "$new" >&2
  exit 1
fi
echo "scripts/doc.sh: manual built without warnings ($tolerated tolerated, listed in $TOLERATED): $OUT/html/index.html"
