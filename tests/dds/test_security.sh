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
# A secured run whose secure match never completes (Fast DDS 2.9.1 under heavy load) is run once
# more from fresh processes, with a RETRY line; every secured run is counted in
# BUILD/tests/secured_runs.log, and the test fails when more than 1 of this script's last 10
# recorded runs needed a retry (with_secured_retry in lib.sh).
source "$(dirname "$0")/lib.sh"
ROGUE="$BUILD/tests/aftc-test-rogue"
QOS="$SRC/deploy/qos/aftc_qos.xml"
SEC="$WORK/sec"
MK="$SRC/deploy/security/make_security.sh"
"$MK" --topic-prefix "$PREFIX" --domains "$DOMAIN-$DOMAIN" --deployment "$PREFIX" "$SEC" > /dev/null
SECURE=(--security "$SEC")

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
# Secure matching takes 0.04-4 s (docs/NOTES.md): the first attempt waits 20 s for the components,
# a second one (with_secured_retry in lib.sh: fresh processes, counted) 60 s.
secured_run() {
  for c in observer controller plant; do start "$c" "${SECURE[@]}" --scenario "$WORK/secured.yaml" --gains "$WORK/gains.yaml"; done
  supervisor "${SECURE[@]}" --gains "$WORK/gains.yaml" --wait $((ATTEMPT == 1 ? 20 : 60)) run "$WORK/secured.yaml" \
    --out "$WORK/secured" > "$WORK/supervisor.log" 2>&1
}
with_secured_retry "secured lockstep run" "$WORK/supervisor.log" secured_run \
  || { cat "$WORK/supervisor.log"; fail "secured supervisor run failed twice"; }
"$BIN/sim/aftc-sim" --scenario "$WORK/secured.yaml" --gains "$WORK/gains.yaml" --out "$WORK/sim" > /dev/null
/usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim/report.json" "$WORK/secured/report.json" 0 \
  || fail "the secured lockstep report differs from the unsecured one"
grep -q "DDS Security on: identity 'plant'" "$WORK/plant.log" || fail "the plant did not run secured"
[ "$(json "$WORK/secured/report.json" "j['transport']['cases'][0]['samples']")" = 6000 ] || fail "secured run incomplete"

# 3. The live secured system, and intruders.
stop_loop || fail "a component did not stop cleanly"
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
status_query() { supervisor "${SECURE[@]}" --wait 2 status --json; }
received() {
  wait_status "'fault_commands_received' in comp('plant')" 30 "$WORK/st.json" \
    || fail "secured status queries did not hear the plant in 30 s: $(cat "$WORK/st.json")"
  status_get "$WORK/st.json" "comp('plant')['fault_commands_received']"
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
wait_status "comp('plant')['fault_commands_received'] == $((before + 1))" 30 "$WORK/st.json" \
  || fail "the plant did not count the supervisor's fault command: $(status_get "$WORK/st.json" "comp('plant')['fault_commands_received']")"
# The dashboard with the supervisor's identity: it hears the secured system and its controls work.
dashboard_bg secdash "${SECURE[@]}"
/usr/bin/python3 "$SRC/tests/dds/dashboard_http.py" secured "$URL_secdash" || fail "the secured dashboard"
stop_cleanly secdash INT
echo "DDS Security: refusals, secured lockstep = unsecured, intruders kept out, the dashboard secured"
