#!/usr/bin/env bash
# The deployment tools: install.sh stages a complete installation; the systemd unit templates are valid (systemd-analyze verify, with the
# built executables in place of the installed ones; any complaint fails), and make_profile.py,
# make_security.sh and install.sh refuse bad input with exit 2 and a message naming it.
#   test_deploy_tools.sh BUILD SRC
set -euo pipefail
BUILD="$1"; SRC="$2"
WORK="$BUILD/tests/deploy_work"; rm -rf "$WORK"; mkdir -p "$WORK/bin" "$WORK/units"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect2() {  # PATTERN CMD...: exit 2 and PATTERN in stderr
  local pattern="$1" rc=0; shift
  "$@" > /dev/null 2> "$WORK/err" || rc=$?
  [ "$rc" -eq 2 ] && grep -q -- "$pattern" "$WORK/err" || { cat "$WORK/err"; fail "'$*': exit $rc, expected 2 with '$pattern'"; }
}
P="$SRC/deploy/qos/make_profile.py"; S="$SRC/deploy/security/make_security.sh"
expect2 "needs --server" "$P" discovery-server
expect2 "'foo' must be ADDR:PORT" "$P" discovery-server --server foo
expect2 "'10.0.0.300' is not an IPv4 address" "$P" unicast-peers --peers 10.0.0.1,10.0.0.300
expect2 "'-3' must be a positive whole number" "$S" --days -3 "$WORK/sec"
expect2 "must be within 0-232" "$S" --domains 5-300 "$WORK/sec"
expect2 "instance 'a b' may use" "$SRC/deploy/systemd/install.sh" "a b"
# The shipped example profiles are what the generator makes from today's aftc_qos.xml.
for f in "multicast:multicast" "discovery_server:discovery-server --server 192.168.1.10:11811" \
         "unicast_peers:unicast-peers --peers 192.168.1.10,192.168.1.11,192.168.1.12"; do
  # shellcheck disable=SC2086
  "$P" ${f#*:} -o "$WORK/${f%%:*}.xml"
  cmp -s "$WORK/${f%%:*}.xml" "$SRC/deploy/qos/multihost_${f%%:*}.xml" \
    || fail "deploy/qos/multihost_${f%%:*}.xml is stale: regenerate it with make_profile.py ${f#*:}"
done
# A profile file made by make_profile.py loads in Fast DDS (the participant starts).
"$P" unicast-peers --peers 127.0.0.1 --interface 127.0.0.1 -o "$WORK/peers.xml"
timeout 20 "$BUILD/components/supervisor/aftc-supervisor" --qos "$WORK/peers.xml" --domain 104 --wait 0.5 status > "$WORK/status.out" 2>&1 \
  && fail "status found components on an empty domain" || [ $? -eq 3 ] || { cat "$WORK/status.out"; fail "the unicast-peers profile does not load"; }

# install.sh staged below a directory: the installation (cmake --install), units, and a complete /etc/aftc/<instance>.
"$SRC/deploy/systemd/install.sh" --build "$BUILD" --root "$WORK/root" car1 > /dev/null
for f in usr/local/bin/aftc-plant usr/local/bin/aftc-supervisor etc/systemd/system/aftc-plant@.service \
         usr/local/share/aftc/qos/aftc_qos.xml usr/local/share/doc/aftc/README.md \
         etc/aftc/car1/aftc.env etc/aftc/car1/qos.xml etc/aftc/car1/scenario.yaml etc/aftc/car1/gains.yaml; do
  [ -s "$WORK/root/$f" ] || fail "install.sh --root did not write $f"
done
grep -q '^AFTC_SCENARIO=/etc/aftc/car1/scenario.yaml$' "$WORK/root/etc/aftc/car1/aftc.env" || fail "aftc.env not made for car1"
grep -q '^vehicle: /etc/aftc/car1/vehicle.yaml$' "$WORK/root/etc/aftc/car1/scenario.yaml" || fail "scenario.yaml does not name the installed vehicle"
grep -q gamma "$WORK/root/etc/aftc/car1/gains.yaml" || fail "no gains made"

if ! command -v systemd-analyze > /dev/null; then echo "systemd-analyze missing: unit files not verified (SKIP)"; exit 77; fi
for c in plant observer controller node supervisor; do ln -s "$BUILD/components/$c/aftc-$c" "$WORK/bin/"; done
for u in "$SRC"/deploy/systemd/*.service; do
  b="$(basename "$u")"; sed "s|/usr/local/bin/|$WORK/bin/|" "$u" > "$WORK/units/${b/@/@test}"
done
rc=0; (cd "$WORK/units" && systemd-analyze verify --man=no ./*.service) > "$WORK/verify.out" 2>&1 || rc=$?
[ "$rc" -eq 0 ] && [ ! -s "$WORK/verify.out" ] || { cat "$WORK/verify.out"; fail "systemd-analyze verify complains"; }
echo "deploy tools: $(ls "$WORK/units" | wc -l) unit templates verified, bad input refused"
