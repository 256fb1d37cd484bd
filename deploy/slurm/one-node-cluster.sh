#!/usr/bin/env bash
# A private one-node Slurm cluster in a directory, for trying campaigns on one machine and for
# aftc's tests and benchmarks: its own munged (own key and socket), slurmctld and slurmd
# (proctrack/linuxproc, task/none, no cgroups, no accounting), its own free ports and state.
# Root only (slurmd runs jobs as their users). Nothing outside DIR is touched.
#
#   one-node-cluster.sh start DIR [CPUS]   start it (CPUS: every core); then: export SLURM_CONF=DIR/slurm.conf
#   one-node-cluster.sh stop DIR           cancel its jobs, stop what start started (SIGTERM, then SIGKILL after 10 s)
set -euo pipefail
cmd="${1:-}"; dir="${2:-}"
[ -n "$cmd" ] && [ -n "$dir" ] || { sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 2; }

stop() {
  local f pid
  if [ -f "$dir/slurmctld.bgpid" ] && [ -f "$dir/slurm.conf" ]; then  # first the jobs, so that no job step outlives slurmd
    SLURM_CONF="$dir/slurm.conf" scancel --quiet --user="$(id -un)" 2> /dev/null || true
    for _ in $(seq 150); do
      [ -z "$(SLURM_CONF="$dir/slurm.conf" squeue -h -o %i 2> /dev/null)" ] && break
      sleep 0.1
    done
  fi
  for f in slurmd slurmctld munged; do
    [ -f "$dir/$f.bgpid" ] || continue
    pid="$(cat "$dir/$f.bgpid")"
    kill -TERM "$pid" 2> /dev/null || true
    for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null || true
    rm -f "$dir/$f.bgpid"
  done
}

case "$cmd" in
  stop) stop; exit 0 ;;
  start) ;;
  *) echo "one-node-cluster.sh: unknown command '$cmd' (start or stop)" >&2; exit 2 ;;
esac
[ "$(id -u)" = 0 ] || { echo "one-node-cluster.sh: root only (slurmd runs jobs as their users)" >&2; exit 2; }
for tool in munged mungekey slurmctld slurmd sinfo; do
  command -v "$tool" > /dev/null || { echo "one-node-cluster.sh: $tool not found (Debian packages slurm-wlm, munge)" >&2; exit 2; }
done
cpus="${3:-$(nproc)}"
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
[ ! -f "$dir/slurmctld.bgpid" ] || { echo "one-node-cluster.sh: $dir runs a cluster already (stop it first)" >&2; exit 2; }
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
chmod 711 "$dir/munge"
trap 'stop' ERR

[ -f "$dir/munge/munge.key" ] || mungekey -c -k "$dir/munge/munge.key"
munged -F --force --socket="$dir/munge/socket" --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/log/munged.log" --seed-file="$dir/munge/seed" > "$dir/log/munged.out" 2>&1 &
echo $! > "$dir/munged.bgpid"
for _ in $(seq 50); do [ -S "$dir/munge/socket" ] && break; sleep 0.1; done
[ -S "$dir/munge/socket" ] || { echo "one-node-cluster.sh: munged did not start: $(cat "$dir/log/munged.out")" >&2; false; }

# Two free ports on the loopback interface.
read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node="$(hostname -s)"
cat > "$dir/slurm.conf" << EOF
# one-node-cluster.sh: a private one-node cluster
ClusterName=aftc-one-node
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=aftc Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$dir/slurm.conf" > "$dir/log/slurmctld.out" 2>&1 &
echo $! > "$dir/slurmctld.bgpid"
slurmd -D -f "$dir/slurm.conf" -N "$node" > "$dir/log/slurmd.out" 2>&1 &
echo $! > "$dir/slurmd.bgpid"
for _ in $(seq 150); do
  [ "$(SLURM_CONF="$dir/slurm.conf" sinfo -h -o %t 2> /dev/null)" = idle ] && break
  sleep 0.2
done
if [ "$(SLURM_CONF="$dir/slurm.conf" sinfo -h -o %t 2> /dev/null)" != idle ]; then
  echo "one-node-cluster.sh: the node did not come up; $dir/log:" >&2
  tail -n 5 "$dir/log/slurmctld.out" "$dir/log/slurmd.out" >&2
  false
fi
echo "one-node-cluster.sh: cluster up in $dir (node $node, $cpus CPUs, ports $ctld_port and $d_port); export SLURM_CONF=$dir/slurm.conf"
