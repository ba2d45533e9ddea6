#!/usr/bin/env bash
# The Debian package, end to end (docs/install.md; CTest test package.deb):
#   1. cpack -G DEB from the build folder (the package of the build the suite tests);
#   2. lintian: no error (warnings printed; docs/install.md lists the remaining tags);
#   3. the package's contents: CLI, libraries, headers, CMake package, Python module in
#      /usr/lib/python3/dist-packages, man page, copyright, changelog;
#   4. dpkg-deb -x into a temporary root: the unpacked CLI runs and says its version;
#      the unpacked Python module imports (PYTHONPATH, nothing else on the path) and
#      plans; the .deb's Version, the CLI's and the module's agree;
#   5. the examples (examples/) configured with CMAKE_PREFIX_PATH=<root>/usr only, built,
#      and run: the CMake package works where it was unpacked (relocatable).
# Usage: deb_test.sh BUILD_DIR SOURCE_DIR WORK_DIR PYTHON GENERATOR CXX SHARED_DATA [LAUNCHER]
set -euo pipefail
build=$1 src=$2 work=$3 python=$4 generator=$5 cxx=$6 shared=$7 launcher=${8:-}
fail() { echo "package.deb: FAIL: $*" >&2; exit 1; }
step() { echo "package.deb: $* ($SECONDS s)"; }

rm -rf "$work"
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT

step "cpack -G DEB"
(cd "$build" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack -G DEB failed"; }
debs=("$work"/out/chargenav_*.deb)
[[ ${#debs[@]} -eq 1 && -f ${debs[0]} ]] || fail "cpack made no single chargenav_*.deb in $work/out: ${debs[*]}"
deb=${debs[0]}
echo "package.deb: $(basename "$deb"), $(stat -c %s "$deb") bytes"

step "lintian"
# NB: --fail-on error: warnings are printed, not failures (infos: docs/install.md). Running as root
# makes lintian say it is not recommended; that line is dropped.
lint_rc=0
lintian --fail-on error "$deb" >"$work/lintian.log" 2>&1 || lint_rc=$?
grep -v "running with root privileges is not recommended" "$work/lintian.log" || true
if ((lint_rc)) || grep -q "^E: " "$work/lintian.log"; then
  fail "lintian reports errors (exit $lint_rc)"
fi
echo "package.deb: lintian: $(grep -c '^E: ' "$work/lintian.log" || true) errors, $(grep -c '^W: ' "$work/lintian.log" || true) warnings"

step "contents"
root=$work/root
dpkg-deb -x "$deb" "$root"
for f in usr/bin/chargenav usr/share/man/man1/chargenav.1.gz usr/share/doc/chargenav/copyright \
         usr/share/doc/chargenav/changelog.gz usr/lib/python3/dist-packages/chargenav/__init__.py \
         usr/include/chargenav/search/planner.hpp; do
  [[ -f $root/$f ]] || fail "the package has no /$f"
done
config=$(find "$root/usr/lib" -path '*/cmake/chargenav/chargenavConfigVersion.cmake' | head -1)
[[ -n $config ]] || fail "the package has no lib/cmake/chargenav/chargenavConfigVersion.cmake"
ls "$root"/usr/lib/python3/dist-packages/chargenav/_chargenav*.so >/dev/null || fail "the package has no Python extension module"
ls "$(dirname "$(dirname "$(dirname "$config")")")"/libchargenav_search.a >/dev/null || fail "the package has no libchargenav_search.a beside its CMake package"
zcat "$root/usr/share/man/man1/chargenav.1.gz" | grep -q '^\.TH CHARGENAV' || fail "the man page is not a chargenav(1) page"
zcat "$root/usr/share/man/man1/chargenav.1.gz" | grep -q 'simulate' || fail "the man page does not list the subcommands (help2man of --help)"
depends=$(dpkg-deb -f "$deb" Depends)
echo "package.deb: Depends: $depends"
for d in libc6 libstdc++6 libyaml-cpp libcairo2 libfftw3 python3-numpy; do
  [[ $depends == *"$d"* ]] || fail "Depends lacks $d (dpkg-shlibdeps, CPACK_DEBIAN_PACKAGE_DEPENDS): $depends"
done

step "versions"
deb_version=$(dpkg-deb -f "$deb" Version)
cli_text=$("$root/usr/bin/chargenav" --version)
cli_version=$(sed -n 's/^chargenav \([0-9][0-9.]*\)\( .*\)\{0,1\}$/\1/p' <<<"$cli_text")
py_out=$(cd / && env -u PYTHONHOME PYTHONPATH="$root/usr/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 "$python" -c "
import chargenav, sys
assert chargenav.__file__.startswith('$root/'), chargenav.__file__
m = chargenav.load_map('$src/data/maps/paper_10x10.txt')
r = chargenav.plan(m)
assert len(r.path) >= 2, r
print(chargenav.__version__)")
cfg_version=$(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")$/\1/p' "$config")
echo "package.deb: dpkg-deb Version '$deb_version', chargenav --version '$cli_text', chargenav.__version__ '$py_out', chargenavConfigVersion.cmake '$cfg_version'"
[[ -n $deb_version && $cli_version == "$deb_version" && $py_out == "$deb_version" && $cfg_version == "$deb_version" ]] ||
  fail "the versions differ"
"$root/usr/bin/chargenav" plan "$src/data/maps/paper_10x10.txt" >/dev/null || fail "the unpacked CLI cannot plan"

step "examples against the unpacked package"
args=(-S "$src/examples" -B "$work/examples" -G "$generator" -DCMAKE_BUILD_TYPE=Release
      "-DCMAKE_PREFIX_PATH=$root/usr" "-DCMAKE_CXX_COMPILER=$cxx" "-DCHARGENAV_SHARED_DATA=$shared")
[[ -n $launcher ]] && args+=("-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher")
cmake "${args[@]}" >"$work/examples-configure.log" 2>&1 || { cat "$work/examples-configure.log"; fail "configuring the examples failed"; }
found=$(sed -n 's/^chargenav_DIR:PATH=//p' "$work/examples/CMakeCache.txt")
[[ $found == "$root/"* ]] || fail "find_package(chargenav) found '$found', not the unpacked package under $root"
cmake --build "$work/examples" --parallel 2 >"$work/examples-build.log" 2>&1 || { cat "$work/examples-build.log"; fail "building the examples failed"; }
ctest --test-dir "$work/examples" --output-on-failure || fail "the examples built against the package failed"
step "passed"
