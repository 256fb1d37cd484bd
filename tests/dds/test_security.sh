#!/usr/bin/env bash
# DDS Security (deploy/security/make_security.sh, --security DIR):
#  - tampered, expired (permissions or certificate), foreign-CA or missing security files are refused before any DDS traffic (exit 2,
#    the message names the file and says what is wrong);
#  - a secured lockstep run (the paper bump, 6 s, Controller I without fault and II with fault)
#    equals aftc-sim's report bit for bit, i.e. the unsecured run's (dds.lockstep_equals_sim);
#  - on the live secured system: a participant without certificates or with another CA's cannot
#    read sensor samples or inject a fault; a certified observer may not create a fault command
#    writer; the certified supervisor can (positive controls show the probes do work);
#  - the dashboard with the supervisor's identity hears the secured system and injects.
source "$(dirname "$0")/lib.sh"
ROGUE="$BUILD/tests/aftc-test-rogue"
QOS="$SRC/deploy/qos/aftc_qos.xml"
SEC="$WORK/sec"
MK="$SRC/deploy/security/make_security.sh"
"$MK" --topic-prefix "$PREFIX" --domains "$DOMAIN-$DOMAIN" --deployment "$PREFIX" "$SEC" > /dev/null
SECURE=(--security "$SEC")

# expect_refused NAME PATTERN CMD...: CMD exits 2 and its stderr contains PATTERN.
expect_refused() {
  local name="$1" pattern="$2" rc=0; shift 2
  "$@" > "$WORK/$name.out" 2> "$WORK/$name.err" || rc=$?
  [ "$rc" -eq 2 ] || { cat "$WORK/$name.err"; fail "$name: exit $rc, expected 2"; }
  grep -q -- "$pattern" "$WORK/$name.err" || { cat "$WORK/$name.err"; fail "$name: no '$pattern' in the error"; }
  echo "refused as expected ($name): $(grep -m1 -- "$pattern" "$WORK/$name.err")"
}
variant() { rm -rf "$WORK/$1"; cp -r "$SEC" "$WORK/$1"; }
OBS=("$BIN/observer/aftc-observer" "${COMMON[@]}" --gains "$WORK/gains.yaml")

# 1. Refused files. Tampered: the signed permissions text edited to allow fault commands.
variant tampered
sed -i "s|<topic>$PREFIX/estimate</topic>|<topic>$PREFIX/fault_command</topic>|" "$WORK/tampered/observer/permissions.p7s"
grep -q "$PREFIX/fault_command" "$WORK/tampered/observer/permissions.p7s" || fail "tampering did not change the file"
expect_refused tampered "permissions.p7s: signature does not verify" "${OBS[@]}" --security "$WORK/tampered"
# Expired: a grant that ended in 2020, correctly signed by the permissions CA.
variant expired
sed -i 's|<not_after>[^<]*</not_after>|<not_after>2020-01-01T00:00:00</not_after>|' "$WORK/expired/observer/permissions.xml"
"$MK" --sign-only "$WORK/expired" > /dev/null
expect_refused expired "permissions grant expired at 2020-01-01T00:00:00" "${OBS[@]}" --security "$WORK/expired"
# Another deployment's permissions (signed by its own CA): not our permissions CA.
"$MK" --topic-prefix "$PREFIX" --domains "$DOMAIN-$DOMAIN" "$WORK/foreign" > /dev/null
variant mixed
cp "$WORK/foreign/observer/permissions.p7s" "$WORK/mixed/observer/permissions.p7s"
expect_refused foreign_permissions "signature does not verify against the permissions CA" "${OBS[@]}" --security "$WORK/mixed"
# An expired certificate (validity ended yesterday), signed by the right identity CA.
variant expired_cert
openssl req -new -key "$SEC/observer/key.pem" -subj "/O=aftc/OU=$PREFIX/CN=observer" -out "$WORK/obs.csr"
openssl x509 -req -in "$WORK/obs.csr" -CA "$SEC/identity_ca.pem" -CAkey "$SEC/ca/identity_ca.key" \
  -CAserial "$SEC/ca/identity_ca.srl" -days -1 -out "$WORK/expired_cert/observer/cert.pem" 2> /dev/null
expect_refused expired_cert "observer/cert.pem: does not verify against the identity CA .*certificate has expired" \
  "${OBS[@]}" --security "$WORK/expired_cert"
variant missing
rm "$WORK/missing/observer/key.pem"
expect_refused missing_key "observer/key.pem: missing" "${OBS[@]}" --security "$WORK/missing"
expect_refused rogue_missing "key.pem: missing" "$ROGUE" read-sensor "$DOMAIN" "$PREFIX" "$QOS" 1 "$WORK/missing" observer

# 2. Secured lockstep run = aftc-sim's report: Controller I without fault and II with fault (its
# observer and compensation), 6 s each.
short_bump "$WORK/bump6.yaml" 6
cp "$WORK/bump6.yaml" "$WORK/secured.yaml"
printf 'cases: [{controller: I, fault: false}, {controller: II, fault: true}]\n' >> "$WORK/secured.yaml"
# Fast DDS 2.9.1: under heavy CPU load a secure match sometimes never completes (seen with load
# average ~11 on 2 cores: a component never heard, or one data path dead). A failed secured run
# is therefore run once more from fresh processes, and says so; a second failure fails the test.
# Secure matching takes 0.04-4 s (docs/NOTES.md): the first attempt waits 20 s for the components,
# the second 60 s.
for attempt in 1 2; do
  for c in observer controller plant; do start "$c" "${SECURE[@]}" --scenario "$WORK/secured.yaml" --gains "$WORK/gains.yaml"; done
  rc=0
  supervisor "${SECURE[@]}" --gains "$WORK/gains.yaml" --wait $((attempt == 1 ? 20 : 60)) run "$WORK/secured.yaml" --out "$WORK/secured" > "$WORK/supervisor.log" 2>&1 || rc=$?
  [ "$rc" -eq 0 ] && break
  [ "$attempt" -eq 2 ] && { cat "$WORK/supervisor.log"; fail "secured supervisor run failed twice"; }
  echo "RETRY: secured run failed (exit $rc, load $(cut -d' ' -f1 /proc/loadavg)): $(grep -m1 'aftc-supervisor:' "$WORK/supervisor.log")"
  kill -TERM "$PID_observer" "$PID_controller" "$PID_plant"; wait "$PID_observer" "$PID_controller" "$PID_plant" || true
done
"$BIN/sim/aftc-sim" --scenario "$WORK/secured.yaml" --gains "$WORK/gains.yaml" --out "$WORK/sim" > /dev/null
/usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim/report.json" "$WORK/secured/report.json" 0 \
  || fail "the secured lockstep report differs from the unsecured one"
grep -q "DDS Security on: identity 'plant'" "$WORK/plant.log" || fail "the plant did not run secured"
[ "$(json "$WORK/secured/report.json" "j['transport']['cases'][0]['samples']")" = 6000 ] || fail "secured run incomplete"

# 3. The live secured system, and intruders.
kill -TERM "$PID_observer" "$PID_controller" "$PID_plant"
wait "$PID_observer" "$PID_controller" "$PID_plant" || fail "a component did not stop cleanly"
start observer "${SECURE[@]}" --scenario "$WORK/bump6.yaml" --gains "$WORK/gains.yaml"
start controller "${SECURE[@]}" --scenario "$WORK/bump6.yaml" --gains "$WORK/gains.yaml"
start plant "${SECURE[@]}" --scenario "$WORK/bump6.yaml" --autostart
supervisor "${SECURE[@]}" --wait 60 status --json > "$WORK/up.json" || fail "secured components not up"
for c in plant observer controller; do
  [ "$(json "$WORK/up.json" "j['components']['$c']['security_subject']")" = "CN=$c,OU=$PREFIX,O=aftc" ] \
    || fail "status does not show the $c as secured with its own certificate"
done
# Positive control: the controller's identity may read sensor samples.
"$ROGUE" read-sensor "$DOMAIN" "$PREFIX" "$QOS" 20 "$SEC" controller > "$WORK/control.out" 2>&1 \
  || { cat "$WORK/control.out"; fail "a certified reader could not read sensor samples (the probe is broken)"; }
# The plant's count of fault commands, from a fresh secured status query: its secure matching
# takes up to seconds (longer than one query waits under load), so the query is repeated (bounded).
received() {
  local v
  for _ in $(seq 10); do
    supervisor "${SECURE[@]}" status --json > "$WORK/st.json" 2>/dev/null || true
    v=$(json "$WORK/st.json" "j['components']['plant']['fault_commands_received']" 2>/dev/null) && { echo "$v"; return 0; }
  done
  fail "10 secured status queries did not hear the plant: $(cat "$WORK/st.json")"
}
before="$(received)"
# The intruders, in parallel, each given 8 s (longer than the control needed to match).
probe() {  # NAME EXPECTED_RC ARGS...
  local name="$1" want="$2"; shift 2
  ( rc=0; "$ROGUE" "$@" > "$WORK/$name.out" 2>&1 || rc=$?; echo "$rc" > "$WORK/$name.rc" ) &
  PROBES+=("$name:$want"); PROBE_PIDS+=($!); PIDS+=($!)
}
PROBES=(); PROBE_PIDS=()
probe nocert_read 10 read-sensor "$DOMAIN" "$PREFIX" "$QOS" 8
probe foreign_read 10 read-sensor "$DOMAIN" "$PREFIX" "$QOS" 8 "$WORK/foreign" controller
probe nocert_inject 10 inject-fault=rogue-nocert "$DOMAIN" "$PREFIX" "$QOS" 8
probe foreign_inject 10 inject-fault=rogue-foreign "$DOMAIN" "$PREFIX" "$QOS" 8 "$WORK/foreign" supervisor
probe observer_inject 11 inject-fault=rogue-observer "$DOMAIN" "$PREFIX" "$QOS" 8 "$SEC" observer
wait "${PROBE_PIDS[@]}"
for p in "${PROBES[@]}"; do
  name="${p%%:*}"; want="${p##*:}"; got="$(cat "$WORK/$name.rc")"
  [ "$got" = "$want" ] || { cat "$WORK/$name.out"; fail "$name: exit $got, expected $want"; }
  echo "intruder $name stopped: $(tail -n 1 "$WORK/$name.out")"
done
grep -q "not granted by the permissions of CN=observer" "$WORK/observer_inject.out" || fail "the refusal does not say why"
[ "$(received)" = "$before" ] || fail "the plant received a fault command from an intruder"
# Positive control: the supervisor's identity injects, and the plant accepts.
supervisor "${SECURE[@]}" inject --kind offset --value 100 --id legit-1 > "$WORK/inject.out" 2>&1 \
  || { cat "$WORK/inject.out"; fail "the certified supervisor could not inject"; }
[ "$(received)" = "$((before + 1))" ] || fail "the plant did not count the supervisor's fault command"
# The dashboard with the supervisor's identity: it hears the secured system and its controls work.
dashboard_bg secdash "${SECURE[@]}"
/usr/bin/python3 "$SRC/tests/dds/dashboard_http.py" secured "$URL_secdash" || fail "the secured dashboard"
stop_cleanly secdash INT
echo "DDS Security: refusals, secured lockstep = unsecured, intruders kept out, the dashboard secured"
