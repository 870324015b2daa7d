#!/usr/bin/env bash
# The main job of the README's first command, given the built xanim binary: render the bundled
# default scene (scenes/default/boxes.x, a 4 s loop of animated boxes) to out/default/ as an EXR
# sequence with PNG copies and a preview GIF, on a half-turn turntable.
set -euo pipefail
xanim="$1"
cd "$(dirname "$0")/.."
"$xanim" info scenes/default/boxes.x
"$xanim" render scenes/default/boxes.x \
  --fps 25 --size 640x360 --spp 8 \
  --turntable 180 --elevation 20 --ground shadow \
  --out out/default/boxes.####.exr --png --preview out/default/boxes.gif
