#!/usr/bin/env bash
# An installation of aftc works on its own: `cmake --install` into a staging prefix, moved to a
# temporary directory outside the source and build trees, ships every file of deploy/ and the
# documentation; from there aftc-design and a short lockstep run over loopback DDS
# (aftc-supervisor launch + run, the installed scenarios) use the installed files only and equal
# the installed aftc-sim bit for bit. The executables must take their defaults (the QoS profiles)
# from PREFIX/share/aftc: their --help and logs name it, never the source tree; as root the
# source tree's deploy/ is also hidden (empty) in a private mount namespace, so that reading it
# fails the run. A missing default file exits 2 naming the paths tried. install.sh of the
# installation stages units running PREFIX/bin/aftc-*. The installed dashboard serves its page from
# PREFIX/share/aftc/dashboard.
#   test_install.sh BUILD SRC DOMAIN
set -euo pipefail
BUILD="$1"; SRC="$2"; DOMAIN="$3"
# As root: re-run in a private mount namespace (nothing mounted there is seen outside). The
# variable carries the namespace left behind: the source tree is hidden only in another one.
ns="$(readlink /proc/self/ns/mnt)"
if [ -z "${AFTC_INSTALL_TEST_NS:-}" ] && [ "$(id -u)" -eq 0 ] && unshare --mount --propagation private true 2> /dev/null; then
  exec env AFTC_INSTALL_TEST_NS="$ns" unshare --mount --propagation private bash "$0" "$@"
fi
private=no; [ -n "${AFTC_INSTALL_TEST_NS:-}" ] && [ "$AFTC_INSTALL_TEST_NS" != "$ns" ] && private=yes
unset AFTC_DATA_DIR FASTRTPS_DEFAULT_PROFILES_FILE
export SKIP_DEFAULT_XML_FILE=1
T="$(mktemp -d /tmp/aftc-install-test.XXXXXX)"
P="$T/opt/aftc"   # the prefix, after the move
D="$P/share/aftc"
RUN="$T/run"
PREFIX="tdeploy_install_$$"
PIDS=()
fail() { echo "FAIL: $*" >&2; exit 1; }

cleanup() {
  local rc=$?
  for pid in "${PIDS[@]:-}"; do [ -n "$pid" ] && kill -TERM "$pid" 2> /dev/null || true; done
  for pid in "${PIDS[@]:-}"; do
    [ -n "$pid" ] || continue
    for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null || true
  done
  # The components `launch` started (pids from its log), if any outlived it: only processes that
  # still carry this test's unique topic prefix.
  if [ -f "$RUN/launch.log" ]; then
    for pid in $(sed -n 's/.*started [a-z]* (pid \([0-9]*\)).*/\1/p' "$RUN/launch.log"); do
      { tr '\0' ' ' < "/proc/$pid/cmdline"; } 2> /dev/null | grep -q -- " $PREFIX " && kill -KILL "$pid" 2> /dev/null || true
    done
  fi
  if [ $rc -ne 0 ]; then
    echo "---- logs of $(basename "$0") (exit $rc)"
    for f in "$RUN"/*.log "$T"/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 30 "$f"; }; done
  fi
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT INT TERM

# 1. Install, then move the prefix: nothing may depend on where it was installed.
cmake --install "$BUILD" --prefix "$T/staging" > "$T/install.log" || fail "cmake --install failed"
mkdir -p "$T/opt" "$RUN"
mv "$T/staging" "$P"
for c in design sim plant observer controller node supervisor; do [ -x "$P/bin/aftc-$c" ] || fail "bin/aftc-$c not installed"; done
# Every file of deploy/'s data directories, unchanged (scripts executable).
(cd "$SRC/deploy" && find qos config scenarios systemd security dashboard -type f ! -path '*/__pycache__/*' ! -name '*.pyc') > "$T/shipped"
[ -s "$T/shipped" ] || fail "no files found in $SRC/deploy"
while read -r f; do
  cmp -s "$SRC/deploy/$f" "$D/$f" || fail "share/aftc/$f missing or not the file of deploy/$f"
  [ ! -x "$SRC/deploy/$f" ] || [ -x "$D/$f" ] || fail "share/aftc/$f is not executable"
done < "$T/shipped"
for f in README.md $(cd "$SRC" && ls docs/*.md); do
  cmp -s "$SRC/$f" "$P/share/doc/aftc/$(basename "$f")" || fail "$f not installed to share/doc/aftc"
done
for f in plot_study.py plot_compare.py; do [ -x "$D/tools/$f" ] || fail "share/aftc/tools/$f not installed"; done

# 2. The source tree is out of reach: cwd outside it, and (as root) its deploy/ hidden.
hidden=no
if [ "$private" = yes ]; then
  mount -t tmpfs -o size=64k,mode=755 aftc-hidden "$SRC/deploy" || fail "cannot hide $SRC/deploy"
  hidden=yes
  [ -z "$(ls -A "$SRC/deploy")" ] || fail "$SRC/deploy still visible"
fi
cd "$RUN"

# 3. Each executable names the installed data directory.
for c in plant observer controller supervisor; do
  "$P/bin/aftc-$c" --help > "$RUN/help_$c.out"
  grep -qF "Data directory (default files): $D (installation)" "$RUN/help_$c.out" \
    || { cat "$RUN/help_$c.out"; fail "aftc-$c --help does not name $D as its data directory"; }
done

# 4. A missing default file: exit 2, the paths tried named.
rc=0; AFTC_DATA_DIR="$T/nowhere" "$P/bin/aftc-supervisor" --domain "$DOMAIN" --wait 0.5 status > /dev/null 2> "$RUN/nowhere.err" || rc=$?
[ "$rc" -eq 2 ] && grep -qF "$T/nowhere/qos/aftc_qos.xml (AFTC_DATA_DIR: no such directory)" "$RUN/nowhere.err" \
  || { cat "$RUN/nowhere.err"; fail "AFTC_DATA_DIR without the QoS file: exit $rc, expected 2 naming the path"; }
if [ "$hidden" = yes ]; then
  # An executable without its share/aftc falls back to the (now empty) source tree: both named.
  mkdir -p "$T/lone/bin" && cp "$P/bin/aftc-plant" "$T/lone/bin/"
  rc=0; "$T/lone/bin/aftc-plant" --domain "$DOMAIN" --scenario "$D/scenarios/paper-bump.yaml" > /dev/null 2> "$RUN/lone.err" || rc=$?
  [ "$rc" -eq 2 ] && grep -qF "$T/lone/share/aftc/qos/aftc_qos.xml (installation: no such directory)" "$RUN/lone.err" \
    && grep -qF "$SRC/deploy/qos/aftc_qos.xml (source tree: no such file)" "$RUN/lone.err" \
    || { cat "$RUN/lone.err"; fail "no data directory: exit $rc, expected 2 naming both paths tried"; }
fi

# 5. Design, then a short lockstep run: launch drives the installed paper bump scenario (its
# vehicle found relative to it, in share/aftc/config), run a 6 s copy (its fault events all before 6 s) with two of its cases
# (at debug: the supervisor logs its QoS file there, stdout being for its results).
"$P/bin/aftc-design" --out gains.yaml > design.log || fail "aftc-design --out failed"
grep -q gamma gains.yaml || fail "gains.yaml without gamma"
sed -e 's/^duration_s: 10$/duration_s: 6/' -e "s|^vehicle: \.\./config/|vehicle: $D/config/|" "$D/scenarios/paper-bump.yaml" > short.yaml
printf 'cases:\n  - {controller: I, fault: false}\n  - {controller: II, fault: true}\n' >> short.yaml
grep -q '^duration_s: 6$' short.yaml || fail "could not shorten the bump scenario"
COMMON=(--domain "$DOMAIN" --topic-prefix "$PREFIX")
"$P/bin/aftc-supervisor" "${COMMON[@]}" --log-level info --scenario "$D/scenarios/paper-bump.yaml" --gains gains.yaml launch > launch.log 2>&1 &
LAUNCH=$!; PIDS+=($LAUNCH)
"$P/bin/aftc-supervisor" "${COMMON[@]}" --log-level debug --gains gains.yaml --wait 30 run short.yaml --out dds > run.log 2>&1 \
  || { cat run.log; fail "supervisor run failed"; }
"$P/bin/aftc-sim" --scenario short.yaml --gains gains.yaml --out sim > sim.log 2>&1 || fail "aftc-sim failed"
/usr/bin/python3 "$SRC/tests/dds/compare_reports.py" sim/report.json dds/report.json 0 \
  || fail "the DDS lockstep report differs from aftc-sim's"
for c in I_nofault II_fault; do [ "$(wc -l < "dds/$c.csv")" -eq 6001 ] || fail "dds/$c.csv incomplete"; done
kill -TERM "$LAUNCH"
rc=0; wait "$LAUNCH" || rc=$?
[ "$rc" -eq 0 ] || fail "launch exited $rc on SIGTERM"

# The dashboard of the installation replays the run from its own page files (share/aftc/dashboard).
"$P/bin/aftc-supervisor" --log-level info dashboard --run dds --listen 127.0.0.1:0 > dashboard.log 2>&1 &
DASH=$!; PIDS+=($DASH)
url=""
for _ in $(seq 100); do url="$(grep -o 'http://127.0.0.1:[0-9]*/' dashboard.log | head -n 1 || true)"; [ -n "$url" ] && break; sleep 0.1; done
[ -n "$url" ] || fail "the installed dashboard printed no address: $(tail -n 3 dashboard.log)"
/usr/bin/python3 - "$url" "$D/dashboard/index.html" <<'PY' || fail "the installed dashboard does not serve its installed page and the run"
import json, sys, urllib.request
url, page = sys.argv[1], open(sys.argv[2], "rb").read()
assert urllib.request.urlopen(url).read() == page
assert json.load(urllib.request.urlopen(url + "api/case?name=II_fault&points=100"))["rows"]
PY
kill -INT "$DASH"; rc=0; wait "$DASH" || rc=$?
[ "$rc" -eq 0 ] || fail "the installed dashboard exited $rc on SIGINT"
! grep -qF "$SRC" dashboard.log || fail "the installed dashboard named the source tree"

# 6. Every process loaded the installed QoS profiles, none a file of the source tree.
qos_line="QoS profiles: $D/qos/aftc_qos.xml (default; data directory: installation)"
for c in observer controller plant; do
  grep -F "[$c]" launch.log | grep -qF "$qos_line" || fail "$c did not log $qos_line"
done
grep -qF "$qos_line" run.log || fail "supervisor run did not log $qos_line"
! grep -qF "$SRC" launch.log run.log || fail "a process named the source tree: $(grep -hF "$SRC" launch.log run.log | head -n 3)"

# 7. install.sh of the installation: units running PREFIX/bin, /etc/aftc/<instance> from share/aftc.
rc=0; "$D/systemd/install.sh" --build "$BUILD" --root "$T/root" car1 > /dev/null 2> install_sh.err || rc=$?
[ "$rc" -eq 2 ] && grep -q "are for deploy/systemd/install.sh of the sources" install_sh.err \
  || { cat install_sh.err; fail "installed install.sh --build: exit $rc, expected 2"; }
"$D/systemd/install.sh" --root "$T/root" car1 > /dev/null || fail "installed install.sh --root failed"
for c in plant observer controller supervisor; do
  grep -qF "ExecStart=$P/bin/aftc-$c " "$T/root/etc/systemd/system/aftc-$c@.service" || fail "aftc-$c@.service does not run $P/bin/aftc-$c"
  grep -qF "Documentation=file://$P/share/doc/aftc/README.md" "$T/root/etc/systemd/system/aftc-$c@.service" \
    || fail "aftc-$c@.service does not name the installed README"
done
for f in aftc.env qos.xml scenario.yaml vehicle.yaml gains.yaml; do [ -s "$T/root/etc/aftc/car1/$f" ] || fail "install.sh did not write /etc/aftc/car1/$f"; done
cmp -s "$D/qos/aftc_qos.xml" "$T/root/etc/aftc/car1/qos.xml" || fail "/etc/aftc/car1/qos.xml is not the installed profile"
echo "installation in $P works on its own (source tree hidden: $hidden): design, lockstep run = aftc-sim, units, install.sh"
