#!/usr/bin/env bash
# Runs every prism check: formatting, clippy (warnings are errors), then every test of every
# crate: the CPU pipeline, the shaders, the scenes and their goldens, the CLI, and the
# CPU-vs-GPU comparison on wgpu for real (lavapipe on a machine without a GPU).
# Installs what it needs first (the software GPU drivers) when missing. Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-gpu-deps.sh
# Mesa's device-select layer is noise on a headless machine.
export NODEVICE_SELECT=1

cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace --no-fail-fast
