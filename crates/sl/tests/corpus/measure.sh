#!/usr/bin/env bash
# Compile rate of the RSL shaders in fetched git mirrors that may not be copied here (the
# RenderMan Repository's "personal use" terms, Pixar's standard shaders): extracts every .sl
# and .h of each mirror's HEAD into a scratch directory, drops byte-identical copies, runs
# `shadermaps sl check` on each shader (include path: the shader's directory, then every
# directory given with -I, relative to the scratch root), and prints the rate and the first
# error of each failure, grouped.
#
#   measure.sh SHADERMAPS_BINARY SCRATCH_DIR [-I REL_DIR]... MIRROR_GIT_DIR...
#
# e.g. (the figures in ARCHITECTURE.md):
#   measure.sh target/debug/shadermaps /tmp/rsl \
#     -I aqsis+aqsis/shaders/include \
#     -I tlanc007+RenderMan_Repository/RMR/Publications/arman/shaders \
#     /work/.mirror/aqsis+aqsis/repo /work/.mirror/tlanc007+RenderMan_Repository/repo
set -euo pipefail
bin=$(realpath "$1"); scratch=$2; shift 2
includes=()
while [ "${1:-}" = "-I" ]; do includes+=("$2"); shift 2; done
mkdir -p "$scratch"
for git in "$@"; do
  name=$(basename "$(dirname "$git")")
  git -C "$git" ls-tree -r --name-only HEAD | grep -E '\.(sl|h)$' | while read -r f; do
    mkdir -p "$scratch/$name/$(dirname "$f")"
    git -C "$git" show "HEAD:$f" > "$scratch/$name/$f" 2>/dev/null || true
  done
done
cd "$scratch"
flags=()
for d in "${includes[@]}"; do flags+=(-I "$scratch/$d"); done
declare -A seen
total=0; ok=0; report=$(mktemp)
while read -r f; do
  sum=$(sha1sum "$f" | cut -d' ' -f1)
  [ -n "${seen[$sum]:-}" ] && continue
  seen[$sum]=1; total=$((total + 1))
  if out=$(timeout 10 "$bin" sl check -I "$(dirname "$f")" "${flags[@]}" "$f" 2>&1); then
    ok=$((ok + 1))
  else
    first=$(printf '%s\n' "$out" | grep -m1 '^error' || echo "error: (no message)")
    printf '%s\t%s\n' "$first" "$f" >> "$report"
  fi
done < <(find . -name '*.sl' | sort)
echo "$total distinct shaders, $ok compile ($((100 * ok / total))%)"
cut -f1 "$report" | sort | uniq -c | sort -rn
echo
sort "$report"
rm -f "$report"
