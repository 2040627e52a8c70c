#!/usr/bin/env bash
# Regenerate docs/paper-reproduction.md's figures and numbers for the paper's two wells.
#
#   bash scripts/make_figures.sh            (from the repository root, or from anywhere)
#
# 1. builds the release binary;
# 2. for each paper well runs `well` and `campbell` (the case as shipped: 10 modes, the
#    paper's basis size; a 50-mode run for the T and L tracks and the near-bit F modes;
#    for the 3D well a run for the F/T coupled pair) into out/reproduction/figures/
#    (gitignored) and copies only the SVGs into docs/figures/<well>/;
# 3. runs scripts/truncation_study.py and scripts/reproduction_numbers.py, which rewrite
#    the generated blocks of docs/paper-reproduction.md.
#
# The mode-shape tracks are chosen from campbell.csv (see docs/paper-reproduction.md):
# track ids are sorted by frequency at rest, highest first, so they depend on --modes;
# each choice below is checked against the expected kind and frequency at rest and a
# warning is printed if the model has changed under it.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

cargo build --release
bin=target/release/drillstring
tmp=out/reproduction/figures
rm -rf "$tmp"
mkdir -p "$tmp"

# check_track DIR TRACK KIND F0_HZ: warn unless the track has that kind and frequency at rest.
check_track() {
    python3 - "$@" <<'EOF'
import csv, sys
d, track, kind, f0 = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
row = next(r for r in csv.DictReader(open(d + "/campbell.csv"))
           if r["track"] == track and float(r["speed_rpm"]) == 0.0)
f = float(row["frequency_hz"])
if row["kind"] != kind or abs(f - f0) > 2e-3 * f0:
    print(f"WARNING: {d}: track {track} is {row['kind']} at {f:.4f} Hz at rest, "
          f"expected {kind} at {f0:.4f} Hz: re-choose the mode-shape tracks", file=sys.stderr)
EOF
}

# copy DIR DEST SUFFIX NAME...: copy DIR/NAME.svg to DEST/NAME$SUFFIX.svg.
copy() {
    local dir=$1 dest=$2 suffix=$3
    shift 3
    mkdir -p "$dest"
    for name in "$@"; do
        cp "$dir/$name.svg" "$dest/$name$suffix.svg"
    done
}

static_figs=(static_displacements contact_forces cross_section axial_force_torque)
campbell_figs=(campbell growth_rate mode_shapes orbits)

# ---- S well ----------------------------------------------------------------------------
case=cases/paper_s_well.toml
dest=docs/figures/paper_s_well
rm -rf "$dest"
"$bin" well "$case" -o "$tmp/s_well" >/dev/null
copy "$tmp/s_well" "$dest" "" well_trajectory

# Paper Figs. 6-11: 10 modes. Fig. 11: track 9, the lowest F mode (0.0219 Hz undamped,
# 0.02176 Hz damped as campbell.csv gives it at 0 rpm), lives in the vertical bottom section
# above the BHA (the bit end); track 0 (0.1482 Hz) in the vertical top section (the surface
# end); at 300 rpm their orbits are circles.
"$bin" campbell "$case" -o "$tmp/s10" --mode-shapes 9,0 --speed 300 >/dev/null
check_track "$tmp/s10" 9 F 0.02176
check_track "$tmp/s10" 0 F 0.1482
copy "$tmp/s10" "$dest" "" "${static_figs[@]}" "${campbell_figs[@]}"

# 50 modes: the first T (track 19, 0.4571 Hz) and L (track 16, 0.5308 Hz) tracks appear.
"$bin" campbell "$case" -o "$tmp/s50" --modes 50 --mode-shapes 19,16 --speed 300 >/dev/null
check_track "$tmp/s50" 19 T 0.4571
check_track "$tmp/s50" 16 L 0.5308
copy "$tmp/s50" "$dest" _50_modes campbell mode_shapes

# ---- 3D well ---------------------------------------------------------------------------
case=cases/paper_3d_well.toml
dest=docs/figures/paper_3d_well
rm -rf "$dest"
"$bin" well "$case" -o "$tmp/3d_well" >/dev/null
copy "$tmp/3d_well" "$dest" "" well_trajectory

# 10 modes: every F mode of the basis lives in the vertical top section (0-200 m, casing 1):
# track 9 (0.1725 Hz) and track 0 (0.7162 Hz), at 300 rpm.
"$bin" campbell "$case" -o "$tmp/d10" --mode-shapes 9,0 --speed 300 >/dev/null
check_track "$tmp/d10" 9 F 0.1725
check_track "$tmp/d10" 0 F 0.7162
copy "$tmp/d10" "$dest" "" "${static_figs[@]}" "${campbell_figs[@]}"

# 50 modes: an F mode near the bit (track 28, 1.5907 Hz: the drill pipe lying on the low
# side just above the BHA, MD 1810-1905 m) next to the lowest surface mode (track 49),
# at 150 rpm (at 300 rpm the near-bit mode has diverged: f = 0).
"$bin" campbell "$case" -o "$tmp/d50" --modes 50 --mode-shapes 49,28 --speed 150 >/dev/null
check_track "$tmp/d50" 49 F 0.1725
check_track "$tmp/d50" 28 F 1.5907
copy "$tmp/d50" "$dest" _50_modes campbell mode_shapes orbits

# Paper Fig. 12, the F/T coupled pair: at 70 rpm the F track 6 (0.3558 Hz at rest) crosses
# the flat T track 5 (0.4017 Hz); there the F mode carries 11 % torsional energy and the T
# mode 9 % flexural energy (campbell.csv n_t, n_f).
"$bin" campbell "$case" -o "$tmp/d10c" --mode-shapes 6,5 --speed 70 >/dev/null
check_track "$tmp/d10c" 6 F 0.3558
check_track "$tmp/d10c" 5 T 0.4017
cp "$tmp/d10c/mode_shapes.svg" "$dest/coupled_mode_shapes.svg"
cp "$tmp/d10c/orbits.svg" "$dest/coupled_orbits.svg"

echo "figures: $(ls docs/figures/paper_s_well | wc -l) SVGs in docs/figures/paper_s_well," \
     "$(ls docs/figures/paper_3d_well | wc -l) in docs/figures/paper_3d_well"

# ---- numbers ---------------------------------------------------------------------------
python3 scripts/truncation_study.py
python3 scripts/reproduction_numbers.py

echo "done in $(($(date +%s) - start)) s"
