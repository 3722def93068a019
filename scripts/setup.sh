#!/usr/bin/env bash
# Sets up everything wavebench needs on a Debian machine, idempotently:
# Debian packages (OpenCV for the C++ detector, chromium for the page test),
# a Python 3.11 virtual environment in .venv with the project installed,
# the CC0 MakeHuman assets in the cache, the reference C++ detector built, and
# MediaPipe (with its bundled pose model) in its own virtual environment for pose_gesture.
# One line per step; each step's output goes to .cache/setup/<step>.log, and a failing
# step prints its log (the last LOG_TAIL lines of it) and the log's path.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(libopencv-dev cmake g++ make pkg-config chromium)
PYTHON=${PYTHON:-python3.11}
VENV=.venv
CACHE=${WAVEBENCH_CACHE:-$PWD/.cache}
LOGS="$CACHE/setup"
LOG_TAIL=200
# pose_gesture's environment: mediapipe needs opencv-contrib-python, which cannot share
# .venv with opencv-python-headless (both are the cv2 package); 0.10.21 is the last release
# with the legacy mp.solutions.pose and numpy < 2. Keep in step with detector_adapters/baselines/pose_gesture.py.
MEDIAPIPE_VENV=${WAVEBENCH_MEDIAPIPE_VENV:-$PWD/.cache/adapters/mediapipe-venv}  # not under WAVEBENCH_CACHE: the adapter finds it from the checkout
MEDIAPIPE_PACKAGES=(mediapipe==0.10.21 "numpy>=1.26,<2" "scipy>=1.11,<1.15")
mkdir -p "$LOGS"

# step NAME DESCRIPTION COMMAND...: run COMMAND with its output in $LOGS/NAME.log
step() {
  local name=$1 what=$2 log="$LOGS/$1.log" started=$SECONDS
  shift 2
  printf 'setup: %s ... ' "$what"
  if "$@" >"$log" 2>&1; then
    echo "ok ($((SECONDS - started)) s)"
  else
    local status=$?
    echo "FAILED (exit $status)"
    local lines
    lines=$(wc -l <"$log")
    if [ "$lines" -gt "$LOG_TAIL" ]; then
      echo "setup: the last $LOG_TAIL of $lines lines of $log:" >&2
    else
      echo "setup: $log:" >&2
    fi
    tail -n "$LOG_TAIL" "$log" >&2
    echo "setup: $what failed; full log: $log" >&2
    exit "$status"
  fi
}

install_debian_packages() {
  apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$@"
}

install_python_packages() {
  "$VENV/bin/pip" install -q --upgrade pip &&
    "$VENV/bin/pip" install -e '.[test]'
}

install_mediapipe() {
  rm -rf "$MEDIAPIPE_VENV" &&
    "$PYTHON" -m venv "$MEDIAPIPE_VENV" &&
    "$MEDIAPIPE_VENV/bin/pip" install -q --upgrade pip &&
    "$MEDIAPIPE_VENV/bin/pip" install "${MEDIAPIPE_PACKAGES[@]}" &&
    "$MEDIAPIPE_VENV/bin/python" -c "import mediapipe.python.solutions.pose" &&
    touch "$MEDIAPIPE_VENV/.installed-$1"
}

build_reference_detector() {
  cmake -S detector_adapters/reference_cpp -B build/reference_cpp -DCMAKE_BUILD_TYPE=Release &&
    cmake --build build/reference_cpp -j 2
}

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  step apt "installing Debian packages (${missing[*]})" install_debian_packages "${missing[@]}"
fi

if ! command -v "$PYTHON" >/dev/null; then
  echo "setup: $PYTHON not found (bpy 5.0.1 needs Python 3.11)" >&2
  exit 1
fi
if [ ! -x "$VENV/bin/python" ]; then
  step venv "creating $VENV" "$PYTHON" -m venv "$VENV"
fi
stamp="$VENV/.installed-$(sha1sum <pyproject.toml | cut -c1-12)"
if [ ! -f "$stamp" ]; then
  step pip "installing Python packages (bpy is large; pip caches it)" install_python_packages
  rm -f "$VENV"/.installed-*
  touch "$stamp"
fi

step assets "fetching the MakeHuman assets" "$VENV/bin/python" -m generator.assets fetch --cache "$CACHE"
if [ -f detector_adapters/reference_cpp/CMakeLists.txt ]; then
  step cpp "building the reference C++ detector" build_reference_detector
fi
mediapipe_stamp=$(echo "${MEDIAPIPE_PACKAGES[*]}" | sha1sum | cut -c1-12)
if [ ! -f "$MEDIAPIPE_VENV/.installed-$mediapipe_stamp" ]; then
  step mediapipe "installing MediaPipe for pose_gesture in $MEDIAPIPE_VENV" install_mediapipe "$mediapipe_stamp"
fi
echo "setup: ready (step logs in $LOGS/)"
