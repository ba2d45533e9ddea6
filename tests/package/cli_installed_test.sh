#!/usr/bin/env bash
# The CLI built against an installed copy of the library (CTest test install.cli;
# docs/install.md): the CLI's sources include the installed public headers only.
#   1. apps/ configured as a project of its own with CMAKE_PREFIX_PATH=PREFIX only (the
#      prefix examples.install fills with `cmake --install`): find_package(chargenav)
#      must find the copy in PREFIX, and no compile command may name the source tree's
#      include/ or src/ (so a private header could not be reached by accident);
#   2. built;
#   3. run: its --version (the same version number), a `plan --smooth bezier` and a
#      `plan --json` on a shipped map print what the in-tree CLI prints (the timings,
#      *time_s, left out: wall clock).
# Usage: cli_installed_test.sh SOURCE_DIR PREFIX WORK_DIR GENERATOR CXX IN_TREE_CLI [LAUNCHER]
set -euo pipefail
src=$1 prefix=$2 work=$3 generator=$4 cxx=$5 in_tree=$6 launcher=${7:-}
fail() { echo "install.cli: FAIL: $*" >&2; exit 1; }
step() { echo "install.cli: $* ($SECONDS s)"; }

[[ -d $prefix/include/chargenav ]] || fail "no installed headers in $prefix/include/chargenav (examples.install runs first)"
rm -rf "$work"
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT

step "configure apps/ against $prefix"
args=(-S "$src/apps" -B "$work/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release
      "-DCMAKE_PREFIX_PATH=$prefix" "-DCMAKE_CXX_COMPILER=$cxx" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
[[ -n $launcher ]] && args+=("-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher")
cmake "${args[@]}" >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configuring apps/ against the installed copy failed"; }
found=$(sed -n 's/^chargenav_DIR:PATH=//p' "$work/build/CMakeCache.txt")
[[ $found == "$prefix/"* ]] || fail "find_package(chargenav) found '$found', not the installed copy under $prefix"
commands=$work/build/compile_commands.json
[[ -f $commands ]] || fail "no compile_commands.json in $work/build"
grep -q '"command"' "$commands" || fail "compile_commands.json lists no compile command"
if grep -E -q -- "-I *$src/(include|src)([/ \"]|$)|-isystem *$src/(include|src)([/ \"]|$)" "$commands"; then
  grep -E -o -- "-I *$src/(include|src)[^ ]*|-isystem *$src/(include|src)[^ ]*" "$commands" | sort -u >&2
  fail "a compile command of the CLI names the source tree's include/ or src/, not the installed headers"
fi

step "build"
cmake --build "$work/build" --parallel 2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "building the CLI against the installed copy failed"; }
cli=$work/build/chargenav
[[ -x $cli ]] || fail "the build made no $cli"

step "run"
v_installed=$("$cli" --version) || fail "'chargenav --version' of the CLI built against the installed copy failed"
v_tree=$("$in_tree" --version)
echo "install.cli: --version: '$v_installed' (in-tree: '$v_tree')"
# NB: the version numbers must agree; the "(git ...)" label after them is read at each
# build (cmake/version.cmake), so an edit since the in-tree build may add "-dirty" there.
number() { sed -n 's/^chargenav \([0-9][0-9.]*\)\( .*\)\{0,1\}$/\1/p' <<<"$1"; }
[[ -n $(number "$v_installed") && $(number "$v_installed") == "$(number "$v_tree")" ]] ||
  fail "--version differs: '$v_installed', in-tree '$v_tree'"
map=$src/data/maps/paper_20x20.txt
"$cli" plan "$map" --planner improved --smooth bezier >"$work/plan.installed" || fail "'chargenav plan $map' failed"
"$in_tree" plan "$map" --planner improved --smooth bezier >"$work/plan.tree"
grep -q '^length_m ' "$work/plan.installed" || { cat "$work/plan.installed"; fail "the plan printed no length_m"; }
if ! diff <(grep -v 'time_s' "$work/plan.tree") <(grep -v 'time_s' "$work/plan.installed"); then
  fail "'plan $map' prints differently from the in-tree CLI (above: < in-tree, > installed)"
fi
# The JSON too (its "options" object is the library's search_options_json()).
"$cli" plan "$map" --json >"$work/json.installed" || fail "'chargenav plan $map --json' failed"
"$in_tree" plan "$map" --json >"$work/json.tree"
untimed() { sed -E 's/"[a-z_]*time_s":[-+0-9.eE]+//g' "$1"; }
grep -q '"options":{' "$work/json.installed" || fail "plan --json printed no options object"
diff <(untimed "$work/json.tree") <(untimed "$work/json.installed") >/dev/null ||
  fail "'plan $map --json' prints differently from the in-tree CLI"
step "passed"
