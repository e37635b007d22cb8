#!/usr/bin/env bash
# cfm — Cohesive Fragment Model solver: the one entry point.
#   ./cfm run SCENE.prm [-n RANKS] [--output DIR] [--quiet] [--strict] [--set 'Path/Entry = v']
#   ./cfm run --help-parameters                               every documented entry
#   ./cfm test                                                the CI test suites
#   ./cfm reproduce R1 [--quick] [-n RANKS] | R2 | R3 | R4 | R5 | R6     a thesis reference case
#   ./cfm bench [--quick]                                     throughput -> output/bench/
#   ./cfm bench --scaling [CELLS]                             1, 2, 4, 8 ranks + projection
#   ./cfm mesh-stats MESH.(msh|geo) [--unit mm]               mesh statistics
#   ./cfm params ROCK.prm                                     a rock's micro-parameters
#   ./cfm law SCENE.prm --path PATH.csv [--interface A-B]     drive one point of a law
#   ./cfm calibrate CALIBRATION.prm [--output DIR]            calibrate a rock (resumable)
# On first use it installs the Debian packages it needs, configures (Release) and
# builds into build/; later calls rebuild only what changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$root/build"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

packages=(cmake make g++ libdeal.ii-dev libgmsh-dev libgtest-dev libmuparser-dev libeigen3-dev libsuitesparse-dev zlib1g-dev libhdf5-openmpi-dev
          numdiff openmpi-bin libopenmpi-dev python3)

ensure_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "cfm: installing Debian packages: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >&2
}

ensure_build() {
  ensure_packages
  if [ ! -f "$build/CMakeCache.txt" ]; then
    echo "cfm: configuring (Release) in build/" >&2
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$root/build.log" 2>&1 ||
      { cat "$root/build.log" >&2; exit 1; }
  fi
  if ! cmake --build "$build" -j "$(nproc)" >"$root/build.log" 2>&1; then
    grep -E "error|Error" "$root/build.log" | head -40 >&2
    echo "cfm: build failed; the full log is in build.log" >&2
    exit 1
  fi
}

command="${1:-help}"
shift || true
case "$command" in
  run)
    ranks=1
    args=()
    while [ $# -gt 0 ]; do
      case "$1" in
        -n) ranks="${2:?-n needs a number of ranks}"; shift 2 ;;
        -n*) ranks="${1#-n}"; shift ;;
        *) args+=("$1"); shift ;;
      esac
    done
    case "$ranks" in
      ''|*[!0-9]*|0) echo "cfm: error: -n '$ranks': the number of ranks must be a positive integer" >&2; exit 2 ;;
    esac
    ensure_build
    if [ "$ranks" = 1 ]; then
      exec "$build/cfm-solver" run "${args[@]}"
    fi
    # Under mpirun a rank's stdout is a pseudo-terminal even when ours is a file:
    # tell the solver whether its progress line may redraw itself.
    if [ -t 1 ]; then export CFM_STDOUT_IS_TERMINAL=1; else export CFM_STDOUT_IS_TERMINAL=0; fi
    # Ctrl-C: Open MPI's mpirun would SIGTERM the ranks only after
    # odls_base_sigkill_timeout (1 s) and SIGKILL them as long again later, maybe
    # while they write. So mpirun runs in its own process group (set -m: the
    # terminal's Ctrl-C reaches this script only) and gets SIGUSR1, which it
    # forwards at once; the ranks finish the step, close the output and exit 130,
    # which mpirun returns. (stdin from /dev/null: a background job reading the
    # terminal would be stopped.)
    set -m
    mpirun -np "$ranks" --oversubscribe "$build/cfm-solver" run "${args[@]}" < /dev/null &
    pid=$!
    trap 'kill -USR1 "$pid" 2>/dev/null || true' INT TERM
    while :; do
      code=0
      wait "$pid" || code=$?
      kill -0 "$pid" 2>/dev/null || break # else wait returned for a signal
    done
    exit "$code"
    ;;
  bench)
    ensure_build
    cd "$root"
    if [ "${1:-}" = "--scaling" ]; then
      # Measured: the 1e6-cell mesh on 1, 2, 4, 8 ranks of the per-rank model
      # (oversubscribed past the cores: only RSS and halo mean anything there);
      # then the projection from METIS partitions of a larger mesh.
      for n in 1 2 4 8; do
        mpirun -np "$n" --oversubscribe "$build/cfm-solver" bench --scaling-ranks
      done
      exec mpirun -np 1 "$build/cfm-solver" bench "$@"
    fi
    exec mpirun -np 2 --oversubscribe "$build/cfm-solver" bench "$@"
    ;;
  reproduce)
    ensure_build
    # R3 (and later cases) are laboratory-test sets: a calibration file with no
    # design, run by the calibration driver (resumable).
    if [ -f "$root/prm/reproduce/${1:-}.prm" ]; then
      case_name="$1"; shift
      exec "$build/cfm-solver" calibrate "$root/prm/reproduce/$case_name.prm" \
        --output "output/reproduce/$case_name" "$@"
    fi
    [ $# -ge 1 ] || exec "$build/cfm-solver" reproduce
    # R1 -n RANKS: the per-rank model and the distributed static solve.
    case_name="$1"; shift
    ranks=1 rest=()
    while [ $# -gt 0 ]; do
      case "$1" in
        -n) ranks="${2:-}"; shift 2 || shift ;;
        *) rest+=("$1"); shift ;;
      esac
    done
    case "$ranks" in
      ''|*[!0-9]*|0) echo "cfm: error: -n '$ranks': the number of ranks must be a positive integer" >&2; exit 2 ;;
    esac
    if [ "$ranks" != 1 ]; then
      [ "$case_name" = R1 ] || { echo "cfm: error: reproduce -n: only R1 runs on several ranks (R2 generates one mesh; R3 to R6 start runs of their own, one process each)" >&2; exit 2; }
      exec mpirun -np "$ranks" --oversubscribe "$build/cfm-solver" reproduce R1 "${rest[@]}" < /dev/null
    fi
    # The shipped scenes by default; a --prm-dir of the caller's comes later and wins.
    exec "$build/cfm-solver" reproduce "$case_name" --prm-dir "$root/prm" "${rest[@]}"
    ;;
  mesh-stats|params|calibrate|law)
    ensure_build
    exec "$build/cfm-solver" "$command" "$@"
    ;;
  test)
    ensure_build
    cd "$build"
    exec ctest -L 'unit|verification|reference|mpi' --output-on-failure -j "$(nproc)" "$@"
    ;;
  build)
    ensure_build
    ;;
  help|-h|--help)
    sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
    ;;
  *)
    echo "cfm: unknown command '$command' (run, test, reproduce, bench, mesh-stats, params, calibrate, law, build, help)" >&2
    exit 2
    ;;
esac
