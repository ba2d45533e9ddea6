#!/usr/bin/env bash
# pip install, end to end (docs/install.md; CTest test package.pip):
#   1. a venv made by Debian's python3 with the system site packages (numpy, pytest,
#      matplotlib, setuptools and wheel from Debian);
#   2. `pip install --no-build-isolation --no-index` of the source tree: setup.py builds
#      the module through CMake (the module target only), no network;
#   3. the installed package is the one imported (not the source or build tree), its
#      __version__ the project's;
#   4. the Python tests (tests/python) run against it, with no PYTHONPATH.
# The CMake build folder of the pip build is kept under WORK_DIR/build between runs (an
# incremental build the second time; ccache when installed); the venv is made anew.
# Usage: pip_test.sh SOURCE_DIR WORK_DIR PYTHON CLI SHARED_DATA VERSION
set -euo pipefail
src=$1 work=$2 python=$3 cli=$4 shared=$5 version=$6
fail() { echo "package.pip: FAIL: $*" >&2; exit 1; }
step() { echo "package.pip: $* ($SECONDS s)"; }

venv=$work/venv
rm -rf "$venv"
mkdir -p "$work"
trap 'rm -rf "$venv"' EXIT
unset PYTHONPATH PYTHONHOME

step "venv"
"$python" -m venv --system-site-packages "$venv"

step "pip install --no-build-isolation --no-index $src"
export CHARGENAV_PIP_BUILD_DIR=$work/build
export CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-2}
# NB: from another folder, so that the source tree's python/ is not on the path.
(cd "$work" && "$venv/bin/python" -m pip install --no-build-isolation --no-index --no-cache-dir \
   --disable-pip-version-check "$src" >"$work/pip.log" 2>&1) || { tail -50 "$work/pip.log"; fail "pip install failed"; }
grep "Successfully installed" "$work/pip.log"
# The build wrote only into CHARGENAV_PIP_BUILD_DIR, nothing into the source tree.
for f in "$src/python/chargenav.egg-info" "$src/chargenav.egg-info"; do
  [[ ! -e $f ]] || fail "pip install wrote $f into the source tree (CHARGENAV_PIP_BUILD_DIR=$CHARGENAV_PIP_BUILD_DIR)"
done

step "import"
site=$("$venv/bin/python" -c "import sysconfig; print(sysconfig.get_path('platlib'))")
got=$(cd / && "$venv/bin/python" -c "
import chargenav
assert chargenav.__file__.startswith('$site/'), chargenav.__file__
assert chargenav._chargenav.__file__.startswith('$site/'), chargenav._chargenav.__file__
print(chargenav.__version__)")
[[ $got == "$version" ]] || fail "chargenav.__version__ is '$got', the project's version is $version"
meta=$("$venv/bin/python" -m pip show chargenav 2>/dev/null | sed -n 's/^Version: //p')
[[ $meta == "$version" ]] || fail "pip show chargenav says Version '$meta', the project's version is $version"
echo "package.pip: chargenav $got installed in $site"

step "tests/python against the installed package"
(cd "$src/tests/python" && env PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg CHARGENAV_CLI="$cli" \
   CHARGENAV_SOURCE_DIR="$src" CHARGENAV_SHARED_DATA="$shared" \
   "$venv/bin/python" -m pytest -q -p no:cacheprovider .) || fail "the Python tests failed against the pip-installed package"
step "passed"
