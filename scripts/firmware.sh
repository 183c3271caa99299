#!/usr/bin/env bash
# Builds the HMC5883L bridge firmware (hardware/firmware/hmc5883l_bridge) for an Arduino Uno or
# Nano (ATmega328P, 16 MHz) into build/firmware/hmc5883l_bridge.{elf,hex}, with Debian's gcc-avr,
# avr-libc and arduino-core-avr (scripts/install-deps.sh). Warnings in the sketch are errors.
#   scripts/firmware.sh [OUT_DIR]
# Flash it: avrdude -p m328p -c arduino -P /dev/ttyUSB0 -b 115200 -U flash:w:build/firmware/hmc5883l_bridge.hex:i
# (-b 57600 for a Nano with the old bootloader; docs/protocols.md).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build/firmware}"
for tool in avr-gcc avr-g++ avr-objcopy; do
  command -v "$tool" >/dev/null || { echo "firmware: $tool missing: run scripts/install-deps.sh" >&2; exit 2; }
done
[ -d /usr/share/arduino/hardware/arduino/avr/cores/arduino ] ||
  { echo "firmware: the Arduino core is missing: run scripts/install-deps.sh (arduino-core-avr)" >&2; exit 2; }
make -s -C "$root/hardware/firmware/hmc5883l_bridge" OUT="$out" -j"$(nproc)"
echo "firmware: $out/hmc5883l_bridge.hex"
