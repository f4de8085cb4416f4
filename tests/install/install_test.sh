#!/usr/bin/env bash
# An installed globe works after its source and build trees are gone. The trees cannot be deleted
# under a running test, so this checks what deleting them would break:
#   1. `cmake --install` of the already-built tree into a temporary prefix, which is then MOVED;
#   2. no installed file contains the source tree's, the build tree's or the install-time path;
#   3. examples/ (copied out) configures and builds as an outside project with find_package(globe)
#      against the moved prefix, without the registry, and its compile lines name neither tree;
#   4. an example and the installed `globe` CLI run from another directory on the installed
#      spot.obj (the CLI's remesh uses the optimized domain maps compiled into the library);
#   5. a one-file program builds with only `pkg-config --cflags --libs globe` and runs, and links
#      with every object of the globe libraries (so globe.pc lists every library they need).
# Usage: install_test.sh SOURCE_DIR BUILD_DIR CMAKE CXX GENERATOR BUILD_TYPE [COMPILER_LAUNCHER]
set -euo pipefail
src=$(realpath "$1")
build=$(realpath "$2")
cmake=$3
cxx=$4
generator=$5
build_type=$6
launcher=${7:-}

work=$(mktemp -d "${TMPDIR:-/tmp}/globe-install-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
# ccache (if the build uses it) then hashes paths relative to $work, so reruns hit the cache.
export CCACHE_BASEDIR=$work
step() { echo "== install test ($SECONDS s): $*"; }
fail() {
  echo "install test FAILED: $*" >&2
  exit 1
}

step "cmake --install $build --prefix $work/stage"
[ -x "$build/bin/globe" ] || fail "$build/bin/globe is not built; run cmake --build $build first"
"$cmake" --install "$build" --prefix "$work/stage" >"$work/install.log" ||
  fail "cmake --install failed (is the whole tree built?): $(tail -3 "$work/install.log")"
mv "$work/stage" "$work/prefix"
prefix=$work/prefix

step "the moved prefix holds the CLI, headers, libraries, CMake package, globe.pc and spot.obj"
pc=$(find "$prefix" -name globe.pc -print -quit)
config=$(find "$prefix" -name globeConfig.cmake -print -quit)
for f in "$prefix/bin/globe" "$prefix/include/globe/domain/domain_map.h" \
  "$prefix/share/globe/spot.obj" "$pc" "$config"; do
  if [ -z "$f" ] || [ ! -e "$f" ]; then
    fail "missing from the installed prefix: ${f:-globe.pc or globeConfig.cmake}"
  fi
done
[ -n "$(find "$prefix" -name libglobe_domain.a)" ] || fail "libglobe_domain.a is not installed"
if [ -d "$src/data/domain_maps" ] && find "$prefix" -name '*.gdm' | grep -q .; then
  fail "installed .gdm files: the domain maps are meant to be compiled into the library"
fi

step "no installed file refers to the source tree, the build tree or the install-time prefix"
binaries=-a
case "$build_type" in
  Debug | RelWithDebInfo)
    # Debug information names the source files, as it should; check the text files only.
    echo "($build_type build: the libraries' and the CLI's debug information is not checked)"
    binaries=-I
    ;;
esac
for p in "$src" "$build" "$work/stage"; do
  if hits=$(grep -rlF $binaries -- "$p" "$prefix"); then
    fail "installed files refer to $p: ${hits//$'\n'/ }"
  fi
done

step "examples/ as an outside project: find_package(globe) from the moved prefix"
mkdir "$work/examples"
cp "$src"/examples/CMakeLists.txt "$src"/examples/*.cpp "$work/examples/"
"$cmake" -S "$work/examples" -B "$work/examples-build" -G "$generator" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} >"$work/examples-configure.log" ||
  fail "configuring examples/ failed: $(tail -5 "$work/examples-configure.log")"
found=$(sed -n 's/^globe_DIR:PATH=//p' "$work/examples-build/CMakeCache.txt")
[ "$found" = "$(dirname "$config")" ] || fail "examples/ found globe in '$found', not in the moved prefix"
"$cmake" --build "$work/examples-build" -j2 >"$work/examples-build.log" ||
  fail "building examples/ failed: $(grep -m3 -i error "$work/examples-build.log")"
for p in "$src" "$build"; do
  ! grep -qF -- "$p" "$work/examples-build/compile_commands.json" ||
    fail "the examples' compile commands refer to $p"
done

step "the example and the installed CLI, run from another directory"
mkdir "$work/run"
cd "$work/run"
cp "$prefix/share/globe/spot.obj" .
"$work/examples-build/example_param_sphere" spot.obj spot-sphere.obj 0
[ -s spot-sphere.obj ] || fail "example_param_sphere wrote no spot-sphere.obj"
"$prefix/bin/globe" --version
"$prefix/bin/globe" remesh spot.obj -n 16 --no-metrics -q -o spot-remesh --json >remesh.json
for f in geometry.npy geometry.exr remesh.obj report.json; do
  [ -s "spot-remesh/$f" ] || fail "globe remesh wrote no spot-remesh/$f"
done
# Watertight, counted here from the OBJ: 8 n^2 = 2048 triangles, every edge in exactly two.
edges=$(awk '$1 == "f" {
    nf++
    for (k = 2; k <= 4; k++) { split($k, a, "/"); v[k] = a[1] }
    for (k = 2; k <= 4; k++) {
      i = v[k]; j = v[k == 4 ? 2 : k + 1]
      e[i < j ? i " " j : j " " i]++
    }
  }
  END { for (x in e) if (e[x] != 2) bad++; printf "%d %d", nf, bad }' spot-remesh/remesh.obj)
[ "$edges" = "2048 0" ] || fail "remesh.obj is not a closed 2048-triangle mesh (faces, bad edges: $edges)"

# The Python module, when the build has it (the `python` install component): imported from the
# moved prefix, not from the build tree.
for site in "$prefix"/lib/python3*/dist-packages; do
  [ -d "$site/globe" ] || continue
  step "import globe from $site"
  where=$(PYTHONPATH=$site /usr/bin/python3 -c 'import globe; print(globe.__file__)') ||
    fail "python3 cannot import the installed globe module"
  case "$where" in "$site"/*) ;; *) fail "import globe found $where, not the installed module" ;; esac
done

step "a program built with pkg-config --cflags --libs globe"
PKG_CONFIG_PATH=$(dirname "$pc")
export PKG_CONFIG_PATH
flags=$(pkg-config --cflags --libs globe) || fail "pkg-config cannot resolve globe.pc"
case "$flags" in *"$prefix"*) ;; *) fail "pkg-config flags do not point into the moved prefix: $flags" ;; esac
cp "$src/tests/install/pkgconfig/hello_globe.cpp" .
# Word splitting of the flags is intended.
# shellcheck disable=SC2086,SC2046
$launcher "$cxx" -std=c++20 -O1 -c hello_globe.cpp $(pkg-config --cflags globe) -o hello_globe.o ||
  fail "compiling with \$(pkg-config --cflags globe) failed"
# shellcheck disable=SC2046
"$cxx" hello_globe.o $(pkg-config --libs globe) -o hello_globe ||
  fail "linking with \$(pkg-config --libs globe) failed"
./hello_globe
# A program pulls in only the objects it uses; linking every object of the globe libraries shows
# that globe.pc's Libs resolve all of them (a stage that links a new library must add it there).
whole=""
rest=""
for f in $flags; do
  case "$f" in
    -lglobe_*) whole="$whole $f" ;;
    -l* | -L* | -pthread) rest="$rest $f" ;;
  esac
done
# shellcheck disable=SC2086
"$cxx" hello_globe.o -Wl,--whole-archive $whole -Wl,--no-whole-archive $rest -o hello_all 2>link.log ||
  fail "globe.pc's Libs leave symbols of the globe libraries undefined: $(grep -m3 'undefined reference' link.log)"
step "passed"
