#!/usr/bin/env bash
# The window's frame time on this machine's software rasterizer (Mesa's
# lavapipe under Xvfb), playing: the default scene, the exact model
# (scenes/large-whip.toml) and presentation mode, at 1280×800 and
# 1600×1000. Each scene runs 60 s long, so it plays through the whole
# measurement; each window draws FRAMES frames and its closing line gives
# the mean frame time over all but the first two (start-up left out).
# The hardware is this machine's, printed first.
#
#   cargo build --release && bash benches/window.sh [FRAMES]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BEAMLAB_BIN:-target/release/beamlab}
frames=${1:-241}
echo "hardware: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for size in 1280x800 1600x1000; do
  for case in "default scene|" "exact model|scenes/large-whip.toml" "presentation mode|--present"; do
    name=${case%%|*}
    arg=${case#*|}
    # shellcheck disable=SC2086
    line=$(xvfb-run -a -s "-screen 0 ${size}x24" "$bin" $arg --size "$size" \
      --set sim.duration=60 --exit-after-frames "$frames" 2>/dev/null | grep '^window:')
    echo "$size  $name: ${line#*; }"
  done
done
