#!/usr/bin/env bash
# Installs the build tree BUILD into a fresh prefix and imports the softdrone module from the
# install location the README names (<prefix>/lib/python3.X/dist-packages), stubs beside it.
set -euo pipefail
build=$1 python=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/softdrone-python-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
site=$("$python" -c 'import sys; print(f"lib/python{sys.version_info[0]}.{sys.version_info[1]}/dist-packages")')
test -f "$work/prefix/$site/softdrone.pyi"
cd "$work"
PYTHONPATH="$work/prefix/$site" "$python" -c "
import softdrone, pathlib
assert pathlib.Path(softdrone.__file__).parent == pathlib.Path('$work/prefix/$site'), softdrone.__file__
print('installed', softdrone.__version__, softdrone.__file__)"
