#!/usr/bin/env bash
# The supervisor's run recording survives its own SIGKILL: the finished case is in report.json
# (written atomically after each case) and the case being recorded is a valid CSV prefix (at most
# a torn last line, which the figure script drops).
source "$(dirname "$0")/lib.sh"
cat > "$WORK/two.yaml" <<YAML
name: two-cases
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 3
road: {type: bump, speed_kmh: 45}
cases: [{controller: I, fault: false}, {controller: II, fault: false}]
YAML
for c in observer controller plant; do start "$c" --scenario "$WORK/two.yaml" --gains "$WORK/gains.yaml"; done
"$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" --gains "$WORK/gains.yaml" --wait 30 run "$WORK/two.yaml" \
  --timing realtime --out "$WORK/run" > "$WORK/supervisor.log" 2>&1 &
SUP=$!; PIDS+=($SUP)
# Kill it while it records the second case (the first one has finished by then), once 500
# samples of it are on disk: those must survive the kill. Waited for as long as the supervisor
# runs (discovery, prepare and the 3 s first case take what a loaded machine needs), bounded 120 s.
CSV2="$WORK/run/II_nofault.csv"
deadline=$((SECONDS + 120))
until [ -f "$CSV2" ] && [ "$(wc -l < "$CSV2")" -gt 501 ]; do
  kill -0 "$SUP" 2>/dev/null || fail "the supervisor ended before 500 samples of the second case were on disk: $(tail -n 3 "$WORK/supervisor.log")"
  [ $SECONDS -lt $deadline ] || fail "500 samples of the second case not on disk within 120 s ($( [ -f "$CSV2" ] && wc -l < "$CSV2" || echo no file))"
  sleep 0.05
done
kill -0 "$SUP" 2>/dev/null || fail "the run ended before it could be killed (500 samples of its last case seen too late)"
kill -KILL "$SUP"; wait "$SUP" 2>/dev/null || true
[ "$(json "$WORK/run/report.json" "len(j['cases'])")" = 1 ] || fail "report.json does not hold the finished case"
[ "$(json "$WORK/run/report.json" "j['cases'][0]['samples']")" = 3000 ] || fail "finished case incomplete"
/usr/bin/python3 - "$CSV2" <<'PY' || fail "the recording of the killed case is not a valid prefix"
import sys
lines = open(sys.argv[1]).read().split("\n")
header = lines[0].split(",")
body = [l for l in lines[1:] if l]
complete = [l for l in body if len(l.split(",")) == len(header)]
assert len(body) - len(complete) <= 1, "more than one torn line"
assert len(complete) >= 500, f"only {len(complete)} of the 500 samples on disk before the kill survived"
ts = [float(l.split(",")[0]) for l in complete]
assert all(b > a for a, b in zip(ts, ts[1:])), "times not increasing"
assert abs(ts[1] - ts[0] - 0.001) < 1e-9 and ts[0] == 0.0, "not the prefix of the run"
print(f"{len(complete)} complete samples survived the kill (t up to {ts[-1]:.3f} s)")
PY
python3 "$SRC/docs/plot_study.py" "$WORK/run" > "$WORK/plot.log" 2>&1 || fail "the figure script cannot read the survived run: $(cat "$WORK/plot.log")"
