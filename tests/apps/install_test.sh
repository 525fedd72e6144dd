#!/bin/bash
# The installed wos (issue 16): `cmake --install` into a fresh prefix and the .deb of `cpack`,
# each run from outside the checkout: `wos --version` names the installed data folder, a
# bundled scenario is planned by name, a stored plan is walked to the goal and replayed (`wos
# view`, its page template from the installed data).
# Usage: install_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"  # not the checkout: nothing may be found relative to the working directory

check() {  # check PREFIX: the wos installed in PREFIX works on its own data
  local prefix=$1 wos=$1/bin/wos
  local version
  version=$("$wos" --version)
  echo "$version"
  if [[ "$version" != *"(data: $prefix/share/wos)"* ]]; then
    echo "FAIL: $wos does not use its own data folder" >&2
    exit 1
  fi
  "$wos" plan rod --params paper --iterations 3000 --seed 1 -o "$work/plan.json"
  "$wos" walk rod --plan "$prefix/share/wos/plans/walks/rod_seed1.json" -o "$work/run" \
    --friction 0.5 --snapshots 0 --no-video
  grep -q '"success": true' "$work/run/summary.json"
  "$wos" view "$work/run" -o "$work/replay.html"  # the page template from the installed data
  grep -q 'wos-replay' "$work/replay.html"
  rm -f "$work/replay.html"
  rm -rf "$work/run" "$work/plan.json"
}

# 1. cmake --install into a prefix of our own.
cmake --install "$build" --prefix "$work/prefix" > /dev/null
check "$work/prefix"

# 2. The Debian package, unpacked (not installed: the test leaves the machine as it was).
(cd "$build" && cpack -G DEB -B "$work/deb" > /dev/null)
deb=$(ls "$work"/deb/wos_*.deb)
dpkg-deb --info "$deb" | grep -E "Package: wos|Depends:.*libmujoco"
dpkg-deb --info "$deb" | grep -E "Depends:.*libjs-three"
dpkg-deb -x "$deb" "$work/root"
check "$work/root/usr"
echo "install test passed"
