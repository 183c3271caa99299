#!/usr/bin/env bash
# Installs everything helmcal needs to build, test and run, from Debian 12's archive only.
# Idempotent: packages already present are left as they are. Run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  ccache          # optional: -DCMAKE_CXX_COMPILER_LAUNCHER=ccache shares objects between work trees
  libeigen3-dev
  libmodbus-dev
  libserialport-dev
  libboost-dev
  libspdlog-dev libfmt-dev
  libyaml-cpp-dev
  libcli11-dev
  nlohmann-json3-dev
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  mbpoll          # a third-party Modbus client, used by the tests against the simulated supply
  chromium fonts-dejavu-core   # headless browser that renders report.html in the tests
  libpng-dev zlib1g-dev      # the report test decodes the browser screenshot
  libxml2-utils   # xmllint: the tests check that every SVG figure is well-formed XML
  clang libclang-rt-14-dev   # fuzzers and sanitizer builds
  help2man        # the man page, made from `helmcal --help` at build time
  dpkg-dev        # dpkg-shlibdeps: the Debian package's dependencies (cpack -G DEB)
  gcc-avr avr-libc arduino-core-avr   # the bridge firmware (scripts/firmware.sh)
  simavr libsimavr-dev libelf-dev     # runs that firmware as an ATmega328P in the tests
  avrdude         # flashes the firmware onto a real Arduino (docs/protocols.md)
  python3         # examples/hil_bdot.py, the hil client the tests run (docs/hil.md)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
