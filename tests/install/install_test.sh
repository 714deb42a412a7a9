#!/usr/bin/env bash
# Installs the built clamber into a temporary prefix, then configures, builds and runs the
# outside project in tests/install/app against it with find_package(clamber).
#   tests/install/install_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(realpath "$1"); build_dir=$(realpath "$2")
work=$(mktemp -d /tmp/clamber_install.XXXXXX)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
for f in lib/cmake/clamber/clamberConfig.cmake lib/libclamber_core.a include/clamber/src/planner/Planner.h bin/clamber; do
  [ -e "$work/prefix/$f" ] || { echo "install test: $f not installed" >&2; exit 1; }
done
# The outside project sees only the prefix: no path into clamber's source or build tree.
cmake -S "$source_dir/tests/install/app" -B "$work/app" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log" 2>&1 || { cat "$work/configure.log" >&2; exit 1; }
if grep -rq "$source_dir" "$work/prefix/lib/cmake/clamber"; then
  echo "install test: the installed package points into the source tree" >&2; exit 1
fi
cmake --build "$work/app" >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; exit 1; }
output=$("$work/app/app" "$source_dir/meshes/wall2d/scene.json")
echo "install test: $output"
[[ $output =~ ^triangles\ [1-9][0-9]*\ grasps\ [1-9][0-9]*$ ]] || { echo "install test: unexpected output" >&2; exit 1; }
# The Python module, when built, installs as a package the interpreter imports from the prefix.
if [ -d "$build_dir/python/clamber" ]; then
  package=$(find "$work/prefix/lib" -path '*-packages/clamber/__init__.py' | head -n 1)
  [ -n "$package" ] || { echo "install test: the Python module was not installed" >&2; exit 1; }
  (cd "$work" && PYTHONPATH=$(dirname "$(dirname "$package")") /usr/bin/python3 -c \
    "import clamber, sys; s = clamber.load_scene(sys.argv[1]); assert clamber.__file__.startswith(sys.argv[2]); print('install test: python', s.space)" \
    "$source_dir/meshes/wall2d/scene.json" "$work/prefix")
fi
