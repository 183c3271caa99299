#!/usr/bin/env bash
# deb_test.sh BUILD_DIR: builds the Debian package from a built tree (cpack -G DEB), checks its
# declared dependencies and contents, unpacks it with dpkg -x into a scratch root (no root
# rights needed) and runs the unpacked helmcal on the packaged quick-check procedure from an
# unrelated folder. The run must complete and take its default config from the unpacked
# share/helmcal (found relative to the executable), not from the source or build tree.
set -euo pipefail

build=$(cd "$1" && pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/helmcal-deb-test.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

fail() {
  echo "deb_test: $*" >&2
  exit 1
}

if ! cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/pkg" >"$scratch/cpack.log" 2>&1; then
  cat "$scratch/cpack.log" >&2
  fail "cpack -G DEB failed (is the tree built? cmake --build $build)"
fi
shopt -s nullglob
debs=("$scratch"/pkg/helmcal_*.deb)
[ ${#debs[@]} -eq 1 ] || fail "expected one helmcal_*.deb in $scratch/pkg, found ${#debs[@]}"
deb=${debs[0]}
echo "deb_test: built $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB)"

depends=$(dpkg-deb --field "$deb" Depends)
echo "deb_test: Depends: $depends"
for lib in libmodbus5 libserialport0 libyaml-cpp0.7 libstdc++6; do
  [[ "$depends" == *"$lib"* ]] || fail "Depends does not declare $lib"
done

root="$scratch/root"
dpkg -x "$deb" "$root"
for f in usr/bin/helmcal \
         usr/share/helmcal/config/simulated.yaml \
         usr/share/helmcal/config/presets/simulated-supply.yaml \
         usr/share/helmcal/procedures/quick-check.yaml \
         usr/share/man/man1/helmcal.1 \
         usr/share/doc/helmcal/README.md; do
  [ -e "$root/$f" ] || fail "the package has no /$f"
done
# The bridge firmware ships where the build made it (gcc-avr installed).
if [ -e "$build/firmware/hmc5883l_bridge.hex" ]; then
  hex="$root/usr/share/helmcal/firmware/hmc5883l_bridge.hex"
  [ -s "$hex" ] || fail "the package has no /usr/share/helmcal/firmware/hmc5883l_bridge.hex"
  head -c1 "$hex" | grep -q ':' || fail "$hex is not an Intel HEX file"
fi
grep -q '^\.TH HELMCAL' "$root/usr/share/man/man1/helmcal.1" || fail "helmcal.1 is not a man page"

mkdir "$scratch/elsewhere"
cd "$scratch/elsewhere"
if ! "$root/usr/bin/helmcal" run "$root/usr/share/helmcal/procedures/quick-check.yaml" --yes \
    >"$scratch/run.log" 2>&1; then
  cat "$scratch/run.log" >&2
  fail "the unpacked helmcal run quick-check.yaml did not complete"
fi
config="$root/usr/share/helmcal/config/simulated.yaml"
grep -qF "on $config (simulated in this process)" "$scratch/run.log" || {
  cat "$scratch/run.log" >&2
  fail "the unpacked helmcal did not take its default config from $config"
}
reports=("$scratch"/elsewhere/runs/*/report.html)
[ ${#reports[@]} -eq 1 ] || fail "no run folder with report.html under $scratch/elsewhere/runs"
echo "deb_test: the unpacked helmcal ran quick-check from $scratch/elsewhere with $config"
