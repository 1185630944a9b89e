#!/usr/bin/env bash
# Render and game-loop figures on a real GPU, in the performance
# document's table format: `render_frame` at 960x540 and 1920x1080 for
# every preset with the sonar rows (`render/sonar/...`: the sonar is a
# CPU ray model, so those read the same with or without a GPU), and the
# game loop at 1920x1080 for every preset. Finishes
# within 10 minutes (short criterion runs). On a machine without a GPU
# (only a software Vulkan driver such as lavapipe) it says so and exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

# The adapter wgpu picks, from the render tool's own log line.
cargo build --release --locked --quiet
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
printf 'duration_s = 1.0\n' >"$probe/probe.toml"
adapter=$(RUST_LOG=info ./target/release/roview render --scenario "$probe/probe.toml" \
  --out "$probe/probe.png" --size 64x36 2>&1 | sed -n 's/.* on \(.*\) to .*/\1/p' | tail -1)
case "${adapter,,}" in
  "" | *llvmpipe* | *lavapipe* | *swiftshader* | *software* | *warp*)
    echo "gpu-bench: no GPU here (adapter: ${adapter:-none}); nothing to measure"
    exit 0
    ;;
esac
echo "gpu-bench: adapter $adapter"
machine="$(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo), $adapter"

# Short runs: 10 samples, 1 s warm-up, 2 s measurement per row.
log="$probe/render.txt"
timeout 240 cargo bench --locked --bench render_frame -- \
  --warm-up-time 1 --measurement-time 2 2>&1 | tee "$log" >/dev/null || true
echo
echo "### render_frame on $machine"
echo
echo "| row | median frame | fps |"
echo "|---|---|---|"
# criterion prints "render/<row>" then "time: [low median high]".
awk '
  /^render\// && !/adapter|skipped/ { row = $1 }
  /time:/ && row != "" {
    gsub(/\[|\]/, "")
    for (i = 1; i <= NF; i++) if ($i == "time:") { v = $(i + 3); u = $(i + 4) }
    ms = (u == "ms") ? v : (u == "µs" || u == "us") ? v / 1000 : (u == "s") ? v * 1000 : v
    printf "| %s | %.2f ms | %.0f |\n", row, ms, 1000 / ms
    row = ""
  }' "$log"

game="$probe/game.txt"
if command -v xvfb-run >/dev/null; then
  ROVIEW_GAME_LOOP_SIZE=1920x1080 ROVIEW_GAME_LOOP_PRESETS=low,medium,high ROVIEW_GAME_LOOP_FIXED=0 \
    timeout 330 cargo bench --locked --bench game_loop 2>&1 | tee "$game" >/dev/null || true
  echo
  echo "### game_loop at 1920x1080 on $machine"
  echo
  echo "| preset | frame | fps | resolution |"
  echo "|---|---|---|---|"
  sed -n 's/^dive frame 1920x1080 \([a-z]*\): \([0-9.]*\) ms a frame (\([0-9.]*\) fps) at \([0-9]*\)%.*/| \1 | \2 ms | \3 | \4% of the preset'"'"'s |/p' "$game"
else
  echo "gpu-bench: xvfb-run missing; the game loop row is skipped"
fi
