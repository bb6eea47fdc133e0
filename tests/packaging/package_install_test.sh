#!/bin/sh
# @brief Builds the Debian package with CPack, unpacks it into a temporary root and runs the programs from there.
# Usage: package_install_test.sh BUILD_DIR
set -eu
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "package_install_test: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$work/pkg" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log" >&2; fail "cpack failed"; }
deb=$(ls "$work"/pkg/*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || fail "cpack made no .deb"
dpkg-deb -x "$deb" "$work/root"
root=$work/root
for f in usr/bin/pomeseg usr/bin/pomeseg-cli usr/bin/pomeseg-armd \
         usr/share/applications/pomeseg.desktop usr/share/icons/hicolor/scalable/apps/pomeseg.svg \
         usr/share/pomeseg/config/default.json usr/share/pomeseg/datasets/scenes/trellis-demo.json; do
  [ -e "$root/$f" ] || fail "the package lacks $f"
done
grep -q '^Exec=pomeseg' "$root/usr/share/applications/pomeseg.desktop" || fail "the desktop entry does not start pomeseg"
depends=$(dpkg-deb -f "$deb" Depends)
echo "$depends" | grep -q 'libqt6' || fail "Depends lacks Qt 6: $depends"
"$root/usr/bin/pomeseg-cli" --help | grep -q 'pomeseg-cli' || fail "pomeseg-cli --help from the package failed"
"$root/usr/bin/pomeseg-armd" --help | grep -q -- '--listen' || fail "pomeseg-armd --help from the package failed"
"$root/usr/bin/pomeseg-cli" robot fk 0 -1.18 0 2.18 0 0.57 3.3161 | grep -q '0.449' || fail "pomeseg-cli robot fk from the package failed"
echo "package_install_test: $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB) installs and runs"
