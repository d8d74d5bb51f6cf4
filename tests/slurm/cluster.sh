#!/usr/bin/env bash
# A single-node Slurm cluster in a private folder, for the sweep tests: its own munge daemon
# (key, socket) and slurmctld + slurmd on free ports, one node with 2 CPUs. Nothing outside the
# folder is touched, so it runs next to (or without) a system Slurm.
#   tests/slurm/cluster.sh start DIR   starts it; prints "export SLURM_CONF=DIR/slurm.conf"
#   tests/slurm/cluster.sh stop DIR    stops the daemons
# Needs slurm-wlm and munge (Debian). Exits non-zero with the reason when it cannot start.
set -u
cmd=${1:?start|stop}; D=${2:?folder}
stop() {
  for p in slurmd slurmctld munged; do
    [ -f "$D/$p.pid" ] && kill "$(cat "$D/$p.pid" 2>/dev/null)" 2>/dev/null
  done
  for i in $(seq 1 50); do
    alive=0
    for p in slurmd slurmctld munged; do
      [ -f "$D/$p.pid" ] && kill -0 "$(cat "$D/$p.pid" 2>/dev/null)" 2>/dev/null && alive=1
    done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for p in slurmd slurmctld munged; do
    [ -f "$D/$p.pid" ] && kill -9 "$(cat "$D/$p.pid" 2>/dev/null)" 2>/dev/null; rm -f "$D/$p.pid"
  done
  return 0
}
if [ "$cmd" = stop ]; then stop; exit 0; fi
fail() { echo "slurm cluster: $*" >&2; stop; exit 1; }
for t in munged mungekey slurmctld slurmd sbatch squeue; do
  command -v "$t" >/dev/null || [ -x "/usr/sbin/$t" ] || fail "$t not found: install slurm-wlm and munge (apt-get install slurm-wlm munge)"
done
PATH=$PATH:/usr/sbin
mkdir -p "$D/state" "$D/spool" "$D/munge" || fail "cannot create $D"
chmod 700 "$D/munge"
# munge: its own key and socket (munged runs as the current user; as root it needs --force)
mungekey --create --keyfile="$D/munge/munge.key" --force 2>"$D/mungekey.err" || fail "mungekey: $(cat "$D/mungekey.err")"
chmod 600 "$D/munge/munge.key"
force=""; [ "$(id -u)" = 0 ] && force="--force"
munged $force --socket="$D/munge/munge.sock" --key-file="$D/munge/munge.key" --pid-file="$D/munged.pid" \
  --log-file="$D/munged.log" --seed-file="$D/munge/seed" 2>"$D/munged.err" || fail "munged: $(cat "$D/munged.err") $(tail -3 "$D/munged.log" 2>/dev/null)"
# two free TCP ports
ports=$(/usr/bin/python3 - <<'PY'
import socket
ss=[socket.socket() for _ in range(2)]
for s in ss: s.bind(("127.0.0.1",0))
print(" ".join(str(s.getsockname()[1]) for s in ss))
PY
) || fail "no free ports"
set -- $ports
host=$(hostname -s)
user=$(id -un)
cat > "$D/slurm.conf" <<CONF
ClusterName=elbowsimtest
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=root
SlurmctldPort=$1
SlurmdPort=$2
AuthType=auth/munge
AuthInfo=socket=$D/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MaxArraySize=100001
MaxJobCount=200000
KillWait=5
InactiveLimit=0
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$D/slurm.conf"
slurmctld -f "$SLURM_CONF" -i 2>"$D/slurmctld.err" || fail "slurmctld: $(cat "$D/slurmctld.err") $(tail -5 "$D/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" 2>"$D/slurmd.err" || fail "slurmd: $(cat "$D/slurmd.err") $(tail -5 "$D/slurmd.log" 2>/dev/null)"
# wait for the node to be idle
for i in $(seq 1 150); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1)
  [ "$state" = idle ] && { echo "export SLURM_CONF=$SLURM_CONF"; exit 0; }
  sleep 0.2
done
fail "the node did not become idle within 30 s (state '${state:-none}'): $(tail -5 "$D/slurmctld.log" 2>/dev/null) | $(tail -5 "$D/slurmd.log" 2>/dev/null)"
