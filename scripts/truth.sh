#!/usr/bin/env bash
# prism against the analytic reference (docs/truth.md): for each scene the reference supports,
# prism's render per vertex (as the scene says) and per fragment (`--per-fragment`), then the
# reference at 16×16 samples a pixel with its convergence (8×8 against 16×16) and both renders
# compared with it; then both compared with the reference at the pixel centres alone (--spp 1),
# which leaves out the pixel's area and keeps the exact surfaces.
#   scripts/truth.sh [OUT_DIR]     (the images stay in OUT_DIR, default a temporary folder)
set -euo pipefail
cargo build --release -q -p prism-cli
prism=${CARGO_TARGET_DIR:-target}/release/prism
out=${1:-$(mktemp -d)}
mkdir -p "$out"
for scene in assets/scenes/chromatic.toml benches/fresnel-sphere.toml assets/scenes/materials.toml \
  assets/scenes/tir.toml assets/scenes/near-plane.toml assets/scenes/phong-refract.toml \
  assets/scenes/transparency.toml; do
  name=$(basename "$scene" .toml)
  echo "== $scene"
  "$prism" render "$scene" -o "$out/$name-prism.png" 2>/dev/null
  "$prism" render "$scene" --per-fragment -o "$out/$name-prism-pf.png" 2>/dev/null
  "$prism" truth "$scene" --converge -o "$out/$name-truth.png" \
    --against "$out/$name-prism.png" --against "$out/$name-prism-pf.png"
  echo "-- the reference at the pixel centres (--spp 1)"
  "$prism" truth "$scene" --spp 1 -o "$out/$name-truth-centres.png" \
    --against "$out/$name-prism.png" --against "$out/$name-prism-pf.png"
done
echo "images in $out"
