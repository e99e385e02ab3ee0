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
# the shaper panel on a beam the shaper was not designed for (ZV 10 % high):
# V at mode 1, the impulses, the sensitivity curve with the true mode marked
$bl render scenes/seed-mistuned.toml --ui --time 1.5 --size 1280x960 --out "$work/ui-mistuned"
cp "$work/ui-mistuned/frame_0000.png" docs/sandbox-shaper-mistuned.png
# the path canvas with a hand-drawn S curve, smoothed, and the rod following it
$bl render scenes/3d-drawn-s-curve.toml --ui --open canvas,-shaper --time 1.2 --size 1280x800 \
    --out "$work/ui-canvas"
cp "$work/ui-canvas/frame_0000.png" docs/sandbox-canvas.png
# compare: ZV (the scene's) against none, ZVD and EI, side by side, with the table
$bl render scenes/seed-paper-shapers.toml --ui --open compare,-shaper --compare none,zvd,ei \
    --time 1.0 --size 1280x800 --out "$work/ui-compare"
cp "$work/ui-compare/frame_0000.png" docs/sandbox-compare.png
# the identify panel after a chirp experiment with 1 % sensor noise
$bl render scenes/ident-chirp.toml --ui --open identify,-shaper --identify chirp --identify-noise 0.01 \
    --time 1.0 --size 1280x900 --out "$work/ui-identify"
cp "$work/ui-identify/frame_0000.png" docs/sandbox-identify.png

# the Explore window: ZV's map over the true beam's frequency error and tip
# mass, the design point ringed, with the recommendation over the box
$bl render scenes/seed-zv-shaped.toml --ui --open explore --time 1.0 --size 1280x800 \
    --out "$work/ui-explore"
cp "$work/ui-explore/frame_0000.png" docs/sandbox-explore.png

# robustness maps: ZV, ZVD, EI and EI2 designed for the seed beam, over the
# true beam's frequency error and damping (per mode, exact; 5 % contour)
$bl robustness scenes/seed-paper-shapers.toml --shapers zv,zvd,ei,ei2 --grid 61x41 \
    --png docs/robustness-seed.png > /dev/null

# identify's figures: the chirp experiment's frequency response (magnitude in
# dB, phase), and the shipped accelerometer record's decay over its spectrum.
$bl identify scenes/ident-chirp.toml --experiment chirp --noise 0.01 \
    --magnitude db --plot docs/identify-frf.png > /dev/null
$bl identify assets/records/decay-accelerometer.csv --input none --time time \
    --output tip_acc --output-kind acceleration --plot docs/identify-decay.png > /dev/null
ls -la docs
