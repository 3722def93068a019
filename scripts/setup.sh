#!/usr/bin/env bash
# Sets up everything wavebench needs on a Debian machine, idempotently:
# Debian packages (OpenCV for the C++ detector, chromium for the page test),
# a Python 3.11 virtual environment in .venv with the project installed,
# the CC0 MakeHuman assets in the cache, and the reference C++ detector built.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(libopencv-dev cmake g++ make pkg-config chromium)
PYTHON=${PYTHON:-python3.11}
VENV=.venv
CACHE=${WAVEBENCH_CACHE:-$PWD/.cache}

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if ! command -v "$PYTHON" >/dev/null; then
  echo "setup: $PYTHON not found (bpy 5.0.1 needs Python 3.11)" >&2
  exit 1
fi
if [ ! -x "$VENV/bin/python" ]; then
  echo "setup: creating $VENV"
  "$PYTHON" -m venv "$VENV"
fi
stamp="$VENV/.installed-$(cat pyproject.toml | sha1sum | cut -c1-12)"
if [ ! -f "$stamp" ]; then
  echo "setup: installing Python packages (bpy is large; pip caches it)"
  "$VENV/bin/pip" install -q --upgrade pip
  "$VENV/bin/pip" install -q -e '.[test]'
  rm -f "$VENV"/.installed-*
  touch "$stamp"
fi

"$VENV/bin/python" -m generator.assets fetch --cache "$CACHE"
if [ -f detector_adapters/reference_cpp/CMakeLists.txt ]; then
  cmake -S detector_adapters/reference_cpp -B build/reference_cpp -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build/reference_cpp -j 2 >/dev/null
fi
echo "setup: ready"
