#!/usr/bin/env bash
# Compares two builds of `benches/profile.rs` on a shared, noisy machine: runs them alternately
# six times (each run is already the minimum of 50 frames) and prints each one's minima.
#   scripts/ab-profile.sh OLD_BINARY NEW_BINARY [ENV=VALUE ...]
# e.g. scripts/ab-profile.sh /tmp/profile-old target/release/deps/profile-HASH THREADS=2 VARYINGS=1
# (`cargo bench -p prism --bench profile --no-run` prints the binary's path)
set -euo pipefail
a=$1 b=$2
shift 2
for _ in 1 2 3 4 5 6; do
  for bin in "$a" "$b"; do
    echo "$bin $(env "$@" "$bin")"
  done
done | awk '
  { n = $1; for (i = 0; i < 5; i++) { v = $(5 + 2 * i); k = n SUBSEP i; if (!(k in m) || v < m[k]) m[k] = v }; seen[n] = 1 }
  END { for (n in seen) printf "%s: vertex %.3f setup %.3f binning %.3f raster %.3f total %.3f ms\n", n, m[n SUBSEP 0], m[n SUBSEP 1], m[n SUBSEP 2], m[n SUBSEP 3], m[n SUBSEP 4] }'
