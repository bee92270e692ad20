#!/usr/bin/env bash
# The speed table and its ablation: each workload as one `prism bench --against` run (CPU and
# wgpu frames in turn in one process), printing wgpu/CPU for the minima and the medians.
#   scripts/against.sh [vulkan|gl] [FRAMES]
# Rows marked "ablation" switch one thing off in prism (an environment variable, or a skip that
# `--ablate` turns off: the same image, with the work the skip saves done anyway) and are compared
# with the workload above them through the ratio to the same wgpu scene.
set -euo pipefail
backend=${1:-vulkan}
frames=${2:-20}
export NODEVICE_SELECT=1
cargo build --release -q -p prism-cli
prism=target/release/prism
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
row() {
  local name=$1
  shift
  env "$@" --json "$out/run.json" >/dev/null
  python3 - "$name" "$out/run.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[2]))
print(f"| {sys.argv[1]} | {j['width']}x{j['height']} | {j['cpu']['min_ms']:.2f} / {j['cpu']['median_ms']:.2f} ms "
      f"| {j['wgpu']['min_ms']:.2f} / {j['wgpu']['median_ms']:.2f} ms | {j['ratio_min']:.2f} / {j['ratio']:.2f} |")
PY
}
bench=("$prism" bench --against "$backend" --frames "$frames" --threads 2)
echo "| workload | size | prism min / median | wgpu ($backend) min / median | wgpu/CPU min / median |"
echo "|---|---|---|---|---|"
row "chromatic sphere, 20k triangles" "${bench[@]}" benches/chromatic-sphere-20k.toml
row "ablation: SSE2 code, not AVX2 (PRISM_SIMD=sse2)" PRISM_SIMD=sse2 "${bench[@]}" benches/chromatic-sphere-20k.toml
row "ablation: scalar sampler (PRISM_SIMD=scalar)" PRISM_SIMD=scalar "${bench[@]}" benches/chromatic-sphere-20k.toml
row "ablation: reference path (PRISM_SHADING=reference)" PRISM_SHADING=reference "${bench[@]}" benches/chromatic-sphere-20k.toml
for skip in channel-lookups early-z blending coverage-ids; do
  row "ablation: --ablate $skip" "${bench[@]}" benches/chromatic-sphere-20k.toml --ablate "$skip"
done
row "Fresnel torus scene" "${bench[@]}" assets/scenes/fresnel.toml --size 1024x1024
row "ablation: the texels as floats (PRISM_TEXELS=floats)" PRISM_TEXELS=floats "${bench[@]}" assets/scenes/fresnel.toml --size 1024x1024
row "default scene, sky box" "${bench[@]}" --size 1024x1024
row "ablation: --ablate sky-last" "${bench[@]}" --size 1024x1024 --ablate sky-last
row "ablation: sky off (--clear)" "${bench[@]}" --size 1024x1024 --clear 0,0,0,1
row "chromatic sphere, 1M triangles" "${bench[@]}" benches/chromatic-sphere-1m.toml
row "chromatic sphere at 4096²" "${bench[@]}" benches/chromatic-sphere-20k.toml --size 4096x4096
row "chromatic sphere, 1024² faces" "${bench[@]}" benches/chromatic-sphere-1024-faces.toml
row "ablation: the faces as floats (PRISM_TEXELS=floats)" PRISM_TEXELS=floats "${bench[@]}" benches/chromatic-sphere-1024-faces.toml
row "chromatic sphere, 4 samples" "${bench[@]}" benches/chromatic-sphere-20k.toml --samples 4
row "chromatic sphere, mipmapped" "${bench[@]}" benches/chromatic-sphere-20k.toml --mipmaps true
row "chromatic sphere, mipmapped, 4 samples" "${bench[@]}" benches/chromatic-sphere-20k.toml --mipmaps true --samples 4
