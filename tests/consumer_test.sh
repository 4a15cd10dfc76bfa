#!/usr/bin/env bash
# Installs the build tree BUILD into a fresh prefix, builds tests/consumer against it with
# find_package(softdrone) and runs it. Everything lives under one temporary folder.
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/softdrone-consumer.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/softdrone"
test -f "$work/prefix/include/softdrone/fem/equilibrium_solver.hpp"
# No public header may include another by a source-layout path (io/..., mesh/...).
if grep -rnE '#include "(io|geometry|mesh|fem|scene|optim|metrics|ik|trajectory|control|mold|study)/' \
     "$work/prefix/include/softdrone"; then
  echo "installed headers include by source-layout paths"; exit 1
fi
cmake -S "$source/tests/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/consumer"
