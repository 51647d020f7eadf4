#!/bin/sh
# Start a single-node Slurm test cluster (munged, slurmctld, slurmd) whose every file lives under
# DIR: munge key and socket, slurm.conf, state, spool, logs and pid files. Run as root.
# Afterwards use the cluster with `SLURM_CONF=DIR/slurm.conf sbatch ...`; stop it with stop.sh DIR.
# Usage: start.sh DIR [CTLD_PORT [SLURMD_PORT]]   (defaults 6817 6818)
# Install the packages first: apt-get install -y slurm-wlm munge
set -eu

dir=${1:?usage: start.sh DIR [CTLD_PORT [SLURMD_PORT]]}
ctld_port=${2:-6817}
slurmd_port=${3:-6818}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
chmod 0755 "$dir"
host=$(hostname -s)

for tool in munged mungekey slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null || { echo "start.sh: $tool not found (apt-get install -y slurm-wlm munge)" >&2; exit 1; }
done

mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
chmod 0700 "$dir/munge"
[ -f "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key"
chmod 0400 "$dir/munge/munge.key"
munged --force \
    --key-file="$dir/munge/munge.key" \
    --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed"

# Slurm rejects a node whose RealMemory exceeds what slurmd measures; stay below MemTotal.
mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)

cat > "$dir/slurm.conf" <<CONF
ClusterName=fibernet-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
# Schedule batch jobs as soon as they are submitted (the default may defer them by 3 s).
SchedulerParameters=batch_sched_delay=0
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=300
MaxArraySize=1001
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host CPUs=2 RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"

# Wait (up to 30 s) until the node is idle.
i=0
while [ $i -lt 60 ]; do
    state=$(sinfo -h -N -n "$host" -o %t 2>/dev/null || true)
    # `idle*` would mean "idle but not responding"; wait for plain `idle`.
    if [ "$state" = idle ]; then
        echo "slurm test cluster up: SLURM_CONF=$SLURM_CONF"
        exit 0
    fi
    sleep 0.5
    i=$((i + 1))
done
echo "start.sh: node $host not idle after 30 s (state: '${state:-none}'); see $dir/log" >&2
exit 1
