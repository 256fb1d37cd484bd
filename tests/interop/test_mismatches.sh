#!/usr/bin/env bash
# What a writer of another DDS implementation (Cyclone DDS, aftc-interop-probe) matches among the
# Fast DDS readers of aftc-plant and aftc-observer, each case one thing off the contract of
# docs/interface.md: the contract matches; a volatile fault_command writer, an XCDR2 writer and
# a periodic writer offering no deadline do not (an incompatible QoS on the writer's side); the
# same members without @key match nothing and raise no incompatibility; another struct under
# aftc's type name matches: Fast DDS 2.9.1 announces no type information (the observer's sensor
# reader, as Cyclone's discovery sees it), so endpoints match by the type name alone.
#   test_mismatches.sh BUILD SRC DOMAIN
source "$(dirname "$0")/../dds/lib.sh"
PROBE="$BUILD/tests/aftc-interop-probe"
[ -x "$PROBE" ] || fail "$PROBE not built"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
start plant --scenario "$SCEN"
start observer --scenario "$SCEN" --gains "$WORK/gains.yaml"
# Both up (status exits 3 without a controller, and lists what it found).
wait_status "sorted(j['components']) == ['observer', 'plant']" 30 "$WORK/up.json" || fail "plant and observer not up: $(cat "$WORK/up.json")"
expect() {
  local case="$1" want="$2" got
  got="$("$PROBE" "$case" "$DOMAIN" "$PREFIX" 3)" || fail "probe $case failed"
  echo "$case: $got"
  [ "$got" = "$want" ] || fail "$case: '$got', expected '$want'"
}
expect fault_command_transient_local "matched=1 incompatible=0 policy=none"
expect fault_command_volatile "matched=0 incompatible=1 policy=durability"
expect sensor_xcdr1 "matched=1 incompatible=0 policy=none"
expect sensor_no_deadline "matched=0 incompatible=1 policy=deadline"
expect sensor_xcdr2 "matched=0 incompatible=1 policy=data_representation"
expect sensor_unkeyed "matched=0 incompatible=0 policy=none"
expect sensor_other_layout "matched=1 incompatible=0 policy=none"
expect sensor_readers "readers=1 type_information=0"
# The Fast DDS side says nothing about any of them.
! grep -qi "incompatible" "$WORK/plant.log" "$WORK/observer.log" || fail "aftc logged an incompatibility"
echo "each mismatch of the contract behaves as docs/interface.md says"
