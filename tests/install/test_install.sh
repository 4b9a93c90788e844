#!/usr/bin/env bash
# Installs the build tree under a fresh prefix, builds the consumer project against it and runs it;
# then runs the installed program on the quickstart campaign and writes its report from the install.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/consumer-configure.log"
cmake --build "$work/consumer" -j2 > "$work/consumer-build.log"
(cd "$work" && ./consumer/consumer > consumer.out)
cat "$work/consumer.out"
grep -qx "points 40" "$work/consumer.out"
# the SENT handbook function F(a/W) (Tada's fit) at 0.3, evaluated here from its formula
awk -v got="$(sed -n 's/^sent_F(0.3) //p' "$work/consumer.out")" 'BEGIN {
  pi = atan2(0, -1); a = 0.3; t = pi * a / 2
  f = sqrt(2 / (pi * a) * sin(t) / cos(t)) * (0.752 + 2.02 * a + 0.37 * (1 - sin(t)) ^ 3) / cos(t)
  if ((got - f) ^ 2 > (1e-9 * f) ^ 2) { print "sent_F(0.3) = " got ", the formula gives " f; exit 1 } }'
version=$(sed -n 's/^project(toughness VERSION \([0-9.]*\).*/\1/p' "$source/CMakeLists.txt")
grep -qx "version $version" "$work/consumer.out"
test -s "$work/consumer.h5"
# the installed program, away from the source tree, with the report package it installed
cd "$work"
"$prefix/bin/toughness" version | grep -q "from $prefix/share/toughness/reports"
"$prefix/bin/toughness" run "$prefix/share/toughness/examples/campaigns/quickstart.json" -o quickstart.h5 -q
env -u PYTHONPATH -u TOUGHNESS_REPORTS_PATH "$prefix/bin/toughness" report quickstart.h5 -o quickstart-report
test -s quickstart-report/index.html && test -s quickstart-report/g_routes.png
echo "install test: consumer and installed quickstart report OK"
