#!/usr/bin/env bash
# The main job of the README's first command, given the built xanim binary: render the bundled
# default scene, spaceport (the chapter's Lab 10.1: a ship takes off, hangar doors open and close,
# two radar domes turn), to out/spaceport/ as an EXR sequence with PNG copies, preview movies
# (MP4 and GIF), a contact sheet and the render's timeline.json.
set -euo pipefail
xanim="$1"
cd "$(dirname "$0")/.."
"$xanim" info scenes/bundled/spaceport/spaceport.x
"$xanim" render scenes/bundled/spaceport/scene.json \
  --size 640x360 --spp 8 \
  --out out/spaceport/spaceport.####.exr --png \
  --preview out/spaceport/spaceport.mp4 --preview out/spaceport/spaceport.gif \
  --contact-sheet out/spaceport/contact-sheet.png
