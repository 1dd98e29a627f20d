#!/usr/bin/env bash
# Install usph into a temporary prefix and build the two out-of-tree example plugins against that installed SDK
# alone: examples/third_party_plugin (wind; its run is compared with the analytic drag relaxation) and
# examples/cohesion_plugin (surface tension; its square drop must round up, and stay square without tension).
# Usage: install_and_run_examples.sh BUILD_DIR EXAMPLES_DIR CMAKE LIBDIR [CXX_COMPILER] [MAKE_PROGRAM]
set -u -o pipefail

build_dir=$1 examples=$2 cmake=$3 libdir=$4 cxx=${5:-} make_program=${6:-}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/usph-install-test.XXXXXX") || { echo "FAIL: mktemp"; exit 1; }
prefix=$work/prefix

fail() {
  echo "FAIL: $*"
  echo "(work folder kept for inspection: $work)"
  exit 1
}
step() { echo "== $*"; }

step "install $build_dir into $prefix"
"$cmake" --install "$build_dir" --prefix "$prefix" > "$work/install.log" 2>&1 ||
  { cat "$work/install.log"; fail "cmake --install $build_dir --prefix $prefix failed"; }
for f in bin/usph include/usph/abi.h include/usph/sdk.hpp "$libdir/cmake/usph/usphConfig.cmake" "$libdir/cmake/usph/usph_add_behavior.cmake"; do
  [ -e "$prefix/$f" ] || fail "the install lacks $f (install rule missing?)"
done

# build_example DIR TARGET: configures and builds the example in DIR against $prefix into $work/build-TARGET.
build_example() {
  local example_dir=$1 target=$2 plugin_build=$work/build-$2
  step "configure $example_dir against the installed SDK"
  local args=(-S "$example_dir" -B "$plugin_build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release)
  [ -n "$cxx" ] && args+=(-DCMAKE_CXX_COMPILER="$cxx")
  [ -n "$make_program" ] && args+=(-DCMAKE_MAKE_PROGRAM="$make_program")
  "$cmake" "${args[@]}" > "$work/configure-$target.log" 2>&1 ||
    { cat "$work/configure-$target.log"; fail "configuring $target against $prefix failed"; }
  # find_package must have found the installed package, not some other usph.
  local found
  found=$(sed -n 's/^usph_DIR:PATH=//p' "$plugin_build/CMakeCache.txt")
  [ "$found" = "$prefix/$libdir/cmake/usph" ] || fail "find_package(usph) used '$found', not $prefix/$libdir/cmake/usph"
  step "build the $target plugin"
  "$cmake" --build "$plugin_build" --parallel 1 > "$work/build-$target.log" 2>&1 ||
    { cat "$work/build-$target.log"; fail "building $target against the installed SDK failed"; }
  [ -f "$plugin_build/$target.so" ] || fail "the build produced no $plugin_build/$target.so"
}

build_example "$examples/third_party_plugin" wind
example_dir=$examples/third_party_plugin plugin_build=$work/build-wind out=$work/out

step "run wind_scene.yaml with the installed usph"
(cd "$work" && USPH_PLUGIN_PATH="$plugin_build" "$prefix/bin/usph" run "$example_dir/wind_scene.yaml" \
  --out "$out" --threads 1 --quiet) > "$work/run.log" 2>&1 ||
  { rc=$?; cat "$work/run.log"; fail "usph run wind_scene.yaml failed (exit $rc)"; }
grep -qF "wind 1.0.0 ($plugin_build/wind.so)" "$work/run.log" ||
  { cat "$work/run.log"; fail "the run did not load wind from $plugin_build"; }
[ -f "$out/stats.csv" ] || fail "the run wrote no $out/stats.csv"

step "compare max_speed in stats.csv with v(t) = u + (v0 - u) exp(-drag t)"
# The scene's values: u = (3, 0) m/s, v0 = (0, 1) m/s, drag k = 2 1/s, max_dt 1e-3 s, end 1 s.
# Explicit Euler multiplies v - u by (1 - k dt) per step where the exact flow multiplies by exp(-k dt); since
# 0 <= exp(-x) - (1 - x) <= x^2/2, telescoping the product bounds the error at time t by
#   |v0 - u| * exp(-k (t - dt)) * k^2 dt t / 2   (dt <= max_dt; first order in dt),
# plus 1e-8 m/s for the 10 significant digits stats.csv prints. At t = 1 s that is 8.6e-4 m/s, while
# v(1) - v(0) is about 2 m/s, so a wrong model (no weight, wrong sign, k or dt off) cannot pass.
awk -F, -v ux=3 -v uy=0 -v v0x=0 -v v0y=1 -v k=2 -v dt=1e-3 -v T=1 '
  NR == 1 {
    if ($11 != "max_speed") { print "FAIL: stats.csv column 11 is \"" $11 "\", not max_speed"; bad = 1; exit 1 }
    next
  }
  $2 == "puff" {
    t = $1 + 0; e = exp(-k * t)
    vx = ux + (v0x - ux) * e; vy = uy + (v0y - uy) * e
    exact = sqrt(vx * vx + vy * vy)
    d0 = sqrt((v0x - ux) ^ 2 + (v0y - uy) ^ 2)
    tol = (t > 0 ? d0 * exp(-k * (t - dt)) * k * k * dt * t / 2 : 0) + 1e-8
    err = $11 - exact; if (err < 0) err = -err
    printf "t = %-4s max_speed %.10f  exact %.10f  |error| %.3g  tolerance %.3g\n", $1, $11, exact, err, tol
    if (err > tol) { print "FAIL: max_speed at t = " $1 " is off by " err " m/s, more than the Euler bound " tol; bad = 1 }
    rows++; last = t
  }
  END {
    if (bad) exit 1
    if (rows != 11) { print "FAIL: expected 11 rows for set puff (t = 0, 0.1, ..., 1), got " rows; exit 1 }
    if (last != T) { print "FAIL: the last frame is at t = " last ", not " T; exit 1 }
  }' "$out/stats.csv" || fail "the wind run does not match the analytic drag relaxation (see above)"

echo "PASS: the wind run matches v(t) = u + (v0 - u) exp(-drag t)"

build_example "$examples/cohesion_plugin" cohesion
# run_drop TENSION: the square drop with that tension, then its roundness per frame (drop_roundness.py).
run_drop() {
  sed "s/tension: 1}/tension: $1}/" "$examples/cohesion_plugin/cohesion_drop.yaml" > "$work/drop_$1.yaml"
  (cd "$work" && USPH_PLUGIN_PATH="$work/build-cohesion" "$prefix/bin/usph" run "$work/drop_$1.yaml" \
    --out "$work/drop_$1" --threads 1 --quiet) > "$work/drop_$1.log" 2>&1 ||
    { rc=$?; cat "$work/drop_$1.log"; fail "usph run of the drop with tension $1 failed (exit $rc)"; }
  /usr/bin/python3 "$here/drop_roundness.py" "$work/drop_$1" 0.01 > "$work/round_$1.txt"
  case $? in
    0) ;;
    77) cat "$work/round_$1.txt"; echo "SKIP: the drop's frames need python3-vtk9 to be read"; rm -rf "$work"; exit 0 ;;
    *) cat "$work/round_$1.txt"; fail "reading the drop's frames failed" ;;
  esac
}
step "run cohesion_drop.yaml with tension 1 and 0; roundness = farthest particle / radius of the equal-area disc"
run_drop 1
run_drop 0
# The square's corner is at 1.25 (sqrt(pi/2) less the half-spacing), a disc at 1; a drop of particles is round when
# its farthest particle is within one spacing of the disc (the script's last line). Eleven frames, 0 to 0.5 s.
awk -v label="tension 1" '$1 == "one_spacing" { bound = $2; next }
  NR == 1 && $4 < 1.2 { print "FAIL: " label ": the drop does not start square (" $4 ")"; bad = 1 }
  NR == 1 { first = $4 } { last = $4; n++ } END {
    printf "%s: roundness %.4f at t = 0, %.4f at t = 0.5 s (round within one spacing: %.4f)\n", label, first, last, bound
    if (n != 11) { print "FAIL: expected 11 frames, got " n; exit 1 }
    if (last > bound || last < 2 - bound) { print "FAIL: " label ": the drop is not round at t = 0.5 s (" last ")"; exit 1 }
    if (bad) exit 1 }' "$work/round_1.txt" || fail "the drop with tension did not round up"
awk -v label="tension 0" '$1 == "frame" { last = $4 } END {
    printf "%s: roundness %.4f at t = 0.5 s\n", label, last
    if (last < 1.2) { print "FAIL: " label ": the drop rounded without surface tension (" last " < 1.2)"; exit 1 } }' \
  "$work/round_0.txt" || fail "the drop without tension did not stay square"

rm -rf "$work"
echo "PASS: the installed SDK builds both example plugins; wind matches its analytic solution, and the cohesion drop rounds up only with surface tension"
