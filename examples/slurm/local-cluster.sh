#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, to run examples/slurm/sweep.sbatch for real
# (CI does, see .ci/run). Needs root and the Debian packages slurm-wlm and munge.
#
#   examples/slurm/local-cluster.sh start   # munged, slurmctld, slurmd; waits for the node
#   examples/slurm/local-cluster.sh stop    # stops the daemons it started, by their pid files
#
# It writes /etc/slurm/slurm.conf (one node of $(nproc) CPUs, one default partition) and
# refuses to replace a slurm.conf it did not write.
set -euo pipefail

MARK="# written by twirl's examples/slurm/local-cluster.sh"
CONF=/etc/slurm/slurm.conf
STATE=/var/spool/twirl-slurm
LOGS=/var/log/twirl-slurm
RUN=/run/twirl-slurm

die() { echo "local-cluster.sh: $*" >&2; exit 1; }

start() {
  [ "$(id -u)" = 0 ] || die "run it as root"
  for cmd in munged slurmctld slurmd sinfo; do
    command -v "$cmd" >/dev/null || die "$cmd not found: apt-get install slurm-wlm munge"
  done
  if [ -e "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    die "$CONF exists and was not written by this script: not replacing it"
  fi
  mkdir -p "$STATE/ctld" "$STATE/d" "$LOGS" "$RUN" /etc/slurm /etc/munge /run/munge /var/lib/munge /var/log/munge
  if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
  chmod 400 /etc/munge/munge.key
  chmod 700 /etc/munge
  host=$(hostname -s)
  cat > "$CONF" <<CONF
$MARK
ClusterName=twirl
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
SlurmctldLogFile=$LOGS/slurmctld.log
SlurmdLogFile=$LOGS/slurmd.log
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=twirl Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  if ! pidof_file /run/munge/munged.pid >/dev/null; then
    runuser -u munge -- munged
  fi
  pidof_file "$RUN/slurmctld.pid" >/dev/null || slurmctld
  pidof_file "$RUN/slurmd.pid" >/dev/null || slurmd
  for _ in $(seq 1 60); do
    case "$(sinfo -h -o %T 2>/dev/null)" in
      idle)
        echo "one-node Slurm cluster up: $(sinfo -h -o '%P %D %c %T')"
        return 0
        ;;
      # A node drained or down in the saved state (a daemon killed mid-run, a
      # full disk) stays so across restarts: this cluster is ours, resume it.
      drain* | down*) scontrol update nodename="$host" state=resume >/dev/null 2>&1 || true ;;
    esac
    sleep 0.5
  done
  sinfo >&2 || true
  tail -n 20 "$LOGS/slurmctld.log" "$LOGS/slurmd.log" >&2 || true
  die "the node did not come up idle within 30 s"
}

# The pid in a pid file, if that process is alive.
pidof_file() {
  [ -s "$1" ] || return 1
  local pid
  pid=$(cat "$1")
  kill -0 "$pid" 2>/dev/null || return 1
  echo "$pid"
}

stop() {
  for file in "$RUN/slurmd.pid" "$RUN/slurmctld.pid" /run/munge/munged.pid; do
    if pid=$(pidof_file "$file"); then
      kill "$pid"
      for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    fi
  done
  echo "one-node Slurm cluster stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  *) die "usage: $0 start|stop" ;;
esac
