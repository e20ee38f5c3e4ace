#!/usr/bin/env bash
# Installs the Debian packages smx needs (only those missing), then configures and builds it
# in ./build (Release, Ninja, ccache). Safe to run again: it only does what is left to do.
#   tools/setup.sh [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake g++ ninja-build ccache pkg-config
  fastddsgen libfastrtps-dev libfastcdr-dev
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev catch2
  libeigen3-dev libpcl-dev libopencv-dev libbullet-dev nlohmann-json3-dev zlib1g-dev
  openssl util-linux iproute2 fastdds-tools libcpp-httplib-dev
  cyclonedds-dev cyclonedds-tools
)
# Node.js and npm, for the test that reads an `smx record` file with the MCAP project's own reader
# and the one that drives the dashboard in headless Chromium (Debian's chromium, playwright-core).
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
packages+=(chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}"
fi

# @mcap/core (the MCAP project's TypeScript reader) from the npm registry, into build/node.
if [ ! -d build/node/node_modules/@mcap/core ]; then
  mkdir -p build/node
  npm install --prefix build/node --no-audit --no-fund --loglevel=error @mcap/core@2.2.2 >> build/node/npm.log 2>&1 \
    || { cat build/node/npm.log; echo "setup: npm install @mcap/core failed"; exit 1; }
fi

# Foxglove's OMG IDL parser and CDR decoder (what Foxglove decodes omgidl channels with), for the tests
# that read the Foxglove views of `smx record` / `smx convert --foxglove`, into build/node.
if [ ! -d build/node/node_modules/@foxglove/omgidl-parser ] || [ ! -d build/node/node_modules/@foxglove/omgidl-serialization ]; then
  mkdir -p build/node
  npm install --prefix build/node --no-audit --no-fund --loglevel=error \
    @foxglove/omgidl-parser@1.1.0 @foxglove/omgidl-serialization@1.0.3 >> build/node/npm.log 2>&1 \
    || { cat build/node/npm.log; echo "setup: npm install @foxglove/omgidl-parser @foxglove/omgidl-serialization failed"; exit 1; }
fi

# playwright-core (no browser download: it drives /usr/bin/chromium), into build/node.
if [ ! -d build/node/node_modules/playwright-core ]; then
  mkdir -p build/node
  npm install --prefix build/node --no-audit --no-fund --loglevel=error playwright-core@1.56.1 >> build/node/npm.log 2>&1 \
    || { cat build/node/npm.log; echo "setup: npm install playwright-core failed"; exit 1; }
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" > build.log 2>&1 || { cat build.log; exit 1; }
# On failure: the failed steps with their compiler messages (a long-running step's progress lines can
# bury them in the log's tail), then the tail.
cmake --build build -j2 >> build.log 2>&1 || { grep -A30 "^FAILED: " build.log | head -120; tail -20 build.log; exit 1; }
echo "setup: built smx in build/ (log: build.log)"
