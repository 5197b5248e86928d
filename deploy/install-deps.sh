#!/usr/bin/env bash
# Installs every Debian 12 package that conav's build, tests and tools need.
# Idempotent: when everything is already installed it only checks and returns.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libompl-dev libnanoflann-dev
  libyaml-cpp-dev libpng-dev zlib1g-dev libturbojpeg0-dev nlohmann-json3-dev libcli11-dev
  libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc prometheus-cpp-dev libcivetweb-dev
  libboost-dev cyclonedds-dev cyclonedds-tools
  libssl-dev openssl
  clang-14 libfuzzer-14-dev
  libsqlite3-dev libpqxx-dev postgresql nginx-light
  chromium
  # systemd-analyze verifies the unit files; stress-ng loads the machine for
  # tests/ci_under_load.sh; curl reads /metrics in tests/benchmarks/store_bench.sh.
  systemd stress-ng curl
)
# Node.js and npm for the browser and MCAP-reader tests (tests/browser): Debian's, unless a
# Node.js is installed already (NodeSource's bundles its own npm and conflicts with Debian's).
command -v npm > /dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The tests' npm packages, pinned by tests/browser/package-lock.json (puppeteer-core drives
# Debian's /usr/bin/chromium: it must download no browser of its own).
browser_tests="$(dirname "$0")/../tests/browser"
if ! cmp -s "$browser_tests/package-lock.json" "$browser_tests/node_modules/.conav-lock"; then
  echo "install-deps: npm packages for tests/browser"
  (cd "$browser_tests" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error &&
    cp package-lock.json node_modules/.conav-lock)
fi
