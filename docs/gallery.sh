#!/usr/bin/env bash
# Makes every picture in docs/ from the scenes, with `beamlab render` (no
# hand-made pictures). Run from the repository root: bash docs/gallery.sh
set -euo pipefail
cargo build --release --quiet
bl=./target/release/beamlab
work=target/gallery
mkdir -p "$work"

# The still in the README: the seed beam at its peak deflection.
$bl render scenes/seed-1d-beam.toml --out "$work/still" --size 1280x720 --time peak \
    --caption "The seed beam at its peak deflection, unshaped" 
cp "$work/still/frame_0000.png" docs/seed-beam.png

# The seed's experiment: the ZV-shaped move, with the unshaped run as a ghost
# beside it, coloured by bending strain.
$bl render scenes/seed-paper-shapers.toml --ghost none --color strain \
    --size 640x360 --fps 20 --from 0.1 --to 2.1 --time-overlay \
    --caption "ZV-shaped (front) against unshaped (ghost)" \
    --out "$work/seed" --gif docs/seed-zv-vs-unshaped.gif

# The strip on a circle with one ZV per axis: the planned path (grey) and the
# shaped path (green) on the floor, the tip's trail, deflection exaggerated 5x.
$bl render scenes/3d-circle-per-axis.toml --color deflection --set view.exaggeration=5.0 \
    --size 640x360 --fps 20 --from 0 --to 2.5 --time-overlay \
    --caption "The strip on a circle, one ZV per axis" \
    --out "$work/circle" --gif docs/circle-per-axis.gif

# the sandbox itself, rendered offscreen with its panels (render --ui): the
# ZV-shaped seed beam mid-move, a lesson step (ZV designed 10 % low), and
# presentation mode
$bl render scenes/seed-zv-shaped.toml --ui --time 0.45 --size 1280x720 --out "$work/ui"
cp "$work/ui/frame_0000.png" docs/sandbox.png
$bl render scenes/seed-paper-shapers.toml --ui --lesson scenes/lessons/3-robustness-mistuned.toml \
    --step 1 --time 1.2 --size 1280x720 --out "$work/ui-lesson"
cp "$work/ui-lesson/frame_0000.png" docs/sandbox-lesson.png
$bl render scenes/seed-zv-shaped.toml --ui --present --time 0.45 --size 1280x720 --out "$work/ui-present"
cp "$work/ui-present/frame_0000.png" docs/sandbox-present.png

# identify's figures: the chirp experiment's frequency response (magnitude in
# dB, phase), and the shipped accelerometer record's decay over its spectrum.
$bl identify scenes/ident-chirp.toml --experiment chirp --noise 0.01 \
    --magnitude db --plot docs/identify-frf.png > /dev/null
$bl identify assets/records/decay-accelerometer.csv --input none --time time \
    --output tip_acc --output-kind acceleration --plot docs/identify-decay.png > /dev/null
ls -la docs
