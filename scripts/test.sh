#!/usr/bin/env bash
# Runs every prism check: formatting, clippy (warnings are errors), then every test of every
# crate: the CPU pipeline, the shaders, the scenes and their goldens, the CLI, and the
# CPU-vs-GPU comparison on wgpu for real (lavapipe on a machine without a GPU), then a short
# fuzzing pass of every fuzz target.
# Installs what it needs first (the software GPU drivers, Chromium) when missing. Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# Each step's wall time goes to stderr, for the CI log.
step() {
    local start=$SECONDS
    "$@"
    echo "test.sh: $* took $((SECONDS - start)) s" >&2
}

# The software GPU drivers, and Chromium for the HTML report's browser test.
step bash scripts/install-gpu-deps.sh chromium
# Mesa's device-select layer is noise on a headless machine.
export NODEVICE_SELECT=1
# One build from scratch, never edited in place: incremental state would only cost time and disk.
export CARGO_INCREMENTAL=0

step cargo fmt --all --check
(cd fuzz && step cargo fmt --check)
step cargo clippy --workspace --all-targets -- -D warnings
step cargo test --workspace --no-fail-fast

# Fuzzing smoke pass (docs/testing.md, "Fuzzing"): every target on its committed seeds, then 10 s
# of new inputs each. Nightly; unoptimised and without a sanitizer, so that its one build of all
# six targets takes about a minute (safe Rust; overflow checks and debug assertions stay on).
if ! cargo fuzz --version >/dev/null 2>&1; then
    step cargo install cargo-fuzz --locked
fi
fuzz_smoke() (
    cd fuzz
    cargo +nightly fuzz build -s none --dev
    for target in scene obj cube_faces pipeline shaders cli; do
        mkdir -p "corpus/$target"
        cargo +nightly fuzz run -s none --dev "$target" "corpus/$target" "seeds/$target" -- \
            -max_total_time=10 -timeout=10 -rss_limit_mb=4096
    done
)
step fuzz_smoke
