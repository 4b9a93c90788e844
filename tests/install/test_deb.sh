#!/usr/bin/env bash
# Builds the Debian package of the build tree with CPack, checks that apt resolves its dependencies on
# this machine (apt-get install --simulate), unpacks it into a fresh root and runs the quickstart
# campaign and its report from there. Usage: test_deb.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
(cd "$build" && cpack -G DEB -B "$work" > "$work/cpack.log")
deb=$(ls "$work"/toughness_*.deb)
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for p in libhdf5 libnlopt-cxx libcholmod python3-matplotlib python3-h5py python3-pandas; do
  grep -q "$p" <<<"$depends" || { echo "the package does not depend on $p"; exit 1; }
done
apt-get install --simulate --no-install-recommends "$deb" > "$work/apt.log" 2>&1 ||
  { cat "$work/apt.log"; exit 1; }
dpkg-deb -c "$deb" | grep "./usr/bin/toughness$" > /dev/null
dpkg-deb -x "$deb" "$work/root"
cd "$work"
env -u PYTHONPATH -u TOUGHNESS_REPORTS_PATH root/usr/bin/toughness version | grep -q "from $work/root/usr/share/toughness/reports"
root/usr/bin/toughness run root/usr/share/toughness/examples/campaigns/quickstart.json -o quickstart.h5 -q
env -u PYTHONPATH -u TOUGHNESS_REPORTS_PATH root/usr/bin/toughness report quickstart.h5 -o quickstart-report
test -s quickstart-report/index.html && test -s quickstart-report/g_routes.png
echo "deb test: $(basename "$deb") installs and runs the quickstart report"
