#!/usr/bin/env bash
# FatigueIK: install what is missing (Debian bookworm), configure, build, then
#   run   - the main job, a short reach study (outputs in ./out/study), or
#   test  - the whole test suite (ctest under xvfb-run), then the core's unit tests again
#           under AddressSanitizer + UndefinedBehaviorSanitizer, then a short libFuzzer run of
#           each fuzz target (clang; Documentation/Hardening.md).
# Usage: bash Scripts/build.sh run|test      (environment: BUILD_DIR, default ./build;
#        SANITIZE_BUILD_DIR, FUZZ_BUILD_DIR; FUZZ_SECONDS per fuzz target, default 15)
set -euo pipefail

mode=${1:-}
case "$mode" in
  run|test) ;;
  *) echo "usage: bash Scripts/build.sh run|test" >&2; exit 2 ;;
esac

top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$top/build}

packages=(cmake g++ make pkg-config libvtk9-dev libeigen3-dev libboost-program-options-dev
  catch2 nlohmann-json3-dev libtbb-dev libbenchmark-dev libpython3-dev xvfb xauth python3-meshio
  pybind11-dev python3-numpy python3-matplotlib)
packages+=(paraview doxygen)
# fatigueik study on MPI (mpirun -np K): OpenMPI, the MPI Debian's VTK (VTK::ParallelMPI) uses.
packages+=(openmpi-bin libopenmpi-dev)
# The study report's test opens report.html in headless Chromium.
packages+=(chromium)
packages+=(clang libclang-rt-14-dev)
# Benchmark-only: Orocos KDL, for the IK benchmark's side-by-side columns.
packages+=(liborocos-kdl-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

echo "== configuring and building in $build"
cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"

if [ "$mode" = run ]; then
  out=$top/out
  mkdir -p "$out"
  "$build/bin/fatigueik" model --sex female --percentile 5
  # The main job: a short reach study (Data/Studies/percentiles.json): a 5th-percentile woman and
  # a 95th-percentile man, standing and seated, each reached point labelled with the fatigue of
  # holding 2 kg there for a minute; tables, envelope charts, pictures and report.html.
  xvfb-run -a "$build/bin/fatigueik" study "$top/Data/Studies/percentiles.json" -o "$out/study"
  # The default body's volume and posture, which Data/ParaView/reach_view.py opens by default.
  xvfb-run -a "$build/bin/fatigueik" reach --strategy direct --chain whole-body --depth 4 \
    --load 2 --hold 60 -o "$out/reach.vtu" --png "$out/reach.png"
  xvfb-run -a "$build/bin/fatigueik" posture -o "$out/standing.vtp" --png "$out/standing.png"
  echo "== open $out/study/report.html in a browser; the volumes are $out/study/cases/*.vtu"
else
  # -noreset: Xvfb otherwise resets when its last client leaves, and a test that connects
  # during the reset gets "bad X server connection" (pvbatch aborted so under ctest -j2).
  (cd "$build" && xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure -j "$(nproc)")
  # The core and its unit tests again under AddressSanitizer and UndefinedBehaviorSanitizer
  # (no VTK): any report fails the run. The quick reject's depth-6 proof is left out there (7
  # minutes under the sanitizers; the plain run above has it, and every reach volume test here
  # runs the reject's code).
  asan=${SANITIZE_BUILD_DIR:-$top/build-sanitize}
  echo "== sanitizer build in $asan"
  cmake -S "$top" -B "$asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFATIGUEIK_BUILD_VTK=OFF \
    -DFATIGUEIK_BUILD_BENCHMARKS=OFF -DFATIGUEIK_BUILD_PYTHON=OFF -DFATIGUEIK_SANITIZE=ON
  cmake --build "$asan" -j "$(nproc)"
  (cd "$asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --output-on-failure -j "$(nproc)" -E "quick reject never rejects")
  # Fuzzing (libFuzzer, clang, core only): each target for FUZZ_SECONDS from the committed
  # corpus; a crash, a sanitizer report, an unexpected exception, a timeout (5 s) or an
  # out-of-memory (2 GiB) fails the run, and the input is left in
  # $fuzz/Testing/Fuzz/work/TARGET/artifacts/.
  fuzz=${FUZZ_BUILD_DIR:-$top/build-fuzz}
  echo "== fuzz build in $fuzz"
  CC=clang CXX=clang++ cmake -S "$top" -B "$fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFATIGUEIK_BUILD_VTK=OFF -DFATIGUEIK_BUILD_BENCHMARKS=OFF -DFATIGUEIK_BUILD_PYTHON=OFF \
    -DFATIGUEIK_FUZZ=ON \
    -DFATIGUEIK_FUZZ_SECONDS="${FUZZ_SECONDS:-15}"
  cmake --build "$fuzz" -j "$(nproc)" --target fatigueik_fuzz
  (cd "$fuzz" && ctest --output-on-failure -L '^fuzz$' -j "$(nproc)")
  # A ParaView user's machine has no libvtk9-dev: the core and fatigueik.core (the numpy API)
  # build with VTK hidden from CMake, link no libvtk, and run without loading VTK.
  novtk=${NOVTK_BUILD_DIR:-$top/build-novtk}
  echo "== build without VTK in $novtk"
  cmake -S "$top" -B "$novtk" -DCMAKE_BUILD_TYPE=Release -DFATIGUEIK_BUILD_VTK=OFF \
    -DCMAKE_DISABLE_FIND_PACKAGE_VTK=ON -DFATIGUEIK_BUILD_PYTHON=ON \
    -DFATIGUEIK_BUILD_BENCHMARKS=OFF -DFATIGUEIK_BUILD_TESTING=OFF
  cmake --build "$novtk" -j "$(nproc)"
  pkg="$novtk/lib/python3/dist-packages"
  if readelf -d "$novtk"/lib/libfatigueik_core.so "$pkg"/fatigueik/core*.so | grep -i 'NEEDED.*vtk'; then
    echo "== the build without VTK links a libvtk" >&2
    exit 1
  fi
  PYTHONPATH="$pkg" /usr/bin/python3 -c '
import sys, fatigueik.core as fc
v = fc.reach(fc.body(sex="female", percentile=5), chain="arm", depth=3, load=1)
assert v["ik_queries"] > 0 and v["volume_lower_m3"] > 0, v
assert not [m for m in sys.modules if m.startswith("vtk")], "VTK was loaded"
print("== fatigueik.core without VTK: arm reach", round(v["volume_estimate_m3"], 3), "m3")'
fi
