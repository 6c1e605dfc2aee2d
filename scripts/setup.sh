#!/usr/bin/env bash
# Installs what plumb needs to build and test on Debian 12, as root: Debian's
# packages, then the report's front-end libraries from the npm registry as
# pinned by report/package-lock.json (`npm ci`). Does nothing (and needs no
# network) when all is there already.
set -euo pipefail

packages=(
  build-essential cmake pkg-config binutils
  libeigen3-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libcli11-dev
  libassimp-dev libtinygltf-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev libmujoco-samples
  chromium
  # scripts/sanitizers.sh: clang for the ASan+UBSan tree and libFuzzer; the
  # sanitizer and libFuzzer runtimes (libclang_rt.*) are in libclang-rt-dev,
  # only a recommendation of clang's, so named here.
  clang libclang-rt-dev
)
# The report (report/): node and npm, Debian's only if none is installed.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

# npm ci in report/ unless node_modules already matches the lock file.
report_dir="$(cd "$(dirname "$0")/.." && pwd)/report"
report_npm() {
  if [ -f "$report_dir/node_modules/.package-lock.json" ] &&
     [ "$report_dir/node_modules/.package-lock.json" -nt "$report_dir/package-lock.json" ]; then
    echo "setup: report/node_modules up to date"
    return 0
  fi
  echo "setup: npm ci in report/"
  (cd "$report_dir" && npm ci --no-audit --no-fund)
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  report_npm
  exit 0
fi
echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: run as root (or install these packages yourself)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
report_npm
