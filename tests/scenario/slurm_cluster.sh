# A throwaway Slurm cluster on this machine, for the Slurm scenario tests
# (sourced by tests/scenario/slurm.sh). Debian's munged, slurmctld and slurmd,
# started by hand in the foreground (no systemd), each node a network and UTS
# namespace of its own (its hostname is its node name), the nodes joined by a
# veth pair as two hosts on one LAN (10.78.0.0/24, multicast routed over it).
# Every file (slurm.conf, the munge key and socket, state, spool, logs) lives
# in the cluster's folder; SLURM_CONF points the Slurm commands at it.
#
# It cannot clash with another Slurm or munge on the machine, nor with a
# second cluster of this file started beside it (ctest -j): the daemons listen
# only inside the cluster's own namespaces (on ports 6917 and 6918, not
# Slurm's defaults) and munged on a socket in the cluster's folder.
#
#   cluster_start DIR NODES CPUS   NODES 1 or 2 (node1, node2); CPUS per node
#   on_node N CMD...               run CMD in node N's namespaces
#   cluster_stop                   cancel every job, stop the daemons, kill what is left in the nodes
# The cluster is stopped by cluster_stop, which the caller's EXIT trap must call. Should the
# caller be killed outright (SIGKILL), the daemons and the nodes' holders die with it (a
# parent-death signal), and a watchdog kills whatever is left in the nodes' namespaces.

cluster_dir= cluster_nodes=0
cluster_holders=() cluster_daemons=() cluster_watchdog=

cluster_say() { printf 'slurm_cluster: %s\n' "$*" >&2; }

# The command line that enters node N's namespaces, in node_enter[]: nsenter's, which runs the
# command as its own process, so that a job's pid is the command's.
node_enter_line() { node_enter=(nsenter -t "${cluster_holders[$(($1 - 1))]}" -n -u); }
on_node() { node_enter_line "$1"; shift; "${node_enter[@]}" "$@"; }

cluster_start() {
  cluster_dir=$1 cluster_nodes=$2
  local cpus=$3 d=$1 n
  for tool in munged slurmctld slurmd srun sbatch sinfo scancel squeue nsenter unshare setpriv ip; do
    command -v "$tool" >/dev/null || { cluster_say "no $tool (tools/troupe setup installs slurm-wlm and munge)"; return 1; }
  done
  mkdir -p "$d"/{munge,state,spool,log}
  chmod 755 "$d/munge"
  head -c 1024 /dev/urandom >"$d/munge/munge.key"
  chmod 400 "$d/munge/munge.key"

  # A node is a network and UTS namespace held open by a sleeping process.
  for ((n = 1; n <= cluster_nodes; n++)); do
    setpriv --pdeathsig KILL unshare -n -u sleep 3600 &
    cluster_holders+=($!)
  done
  sleep 0.2
  for ((n = 1; n <= cluster_nodes; n++)); do on_node $n hostname "node$n"; done
  # Should the caller be killed outright, this watchdog (a session of its own, no child of the
  # caller's) kills what is left in the nodes once the caller is gone: a job's slurmstepd outlives
  # its slurmd, and its steps would go on.
  local nets=()
  for pid in "${cluster_holders[@]}"; do nets+=("$(readlink "/proc/$pid/ns/net")"); done
  setsid bash -c 'caller=$1; shift
    while kill -0 "$caller" 2>/dev/null; do sleep 1; done
    for dir in /proc/[0-9]*; do
      ns=$(readlink "$dir/ns/net" 2>/dev/null) || continue
      for net in "$@"; do [[ $ns == "$net" ]] && kill -9 "${dir#/proc/}" 2>/dev/null; done
    done' cluster-watchdog $$ "${nets[@]}" </dev/null >/dev/null 2>&1 &
  cluster_watchdog=$!
  # glibc resolves no IPv4 address in a namespace with loopback alone, so even one node gets a veth pair.
  if ((cluster_nodes == 1)); then
    on_node 1 ip link add veth1 type veth peer name veth1b
    on_node 1 ip link set veth1b up
  else
    on_node 1 ip link add veth1 type veth peer name veth2 netns "${cluster_holders[1]}"
  fi
  for ((n = 1; n <= cluster_nodes; n++)); do
    on_node $n ip addr add "10.78.0.$n/24" dev "veth$n"
    on_node $n ip link set lo up
    on_node $n ip link set "veth$n" up
    on_node $n ip route add 224.0.0.0/4 dev "veth$n"
  done

  local names nodes_conf=
  for ((n = 1; n <= cluster_nodes; n++)); do
    nodes_conf+="NodeName=node$n NodeAddr=10.78.0.$n CPUs=$cpus State=UNKNOWN"$'\n'
  done
  names=$(seq -f 'node%g' -s, 1 "$cluster_nodes")
  cat >"$d/slurm.conf" <<EOF
ClusterName=troupe-test
SlurmctldHost=node1(10.78.0.1)
SlurmctldPort=6917
SlurmdPort=6918
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool/%n
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd-%n.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
KillWait=5
$nodes_conf
PartitionName=troupe Nodes=$names Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$d/slurm.conf

  setpriv --pdeathsig KILL munged -F -f --socket="$d/munge/munge.socket" --key-file="$d/munge/munge.key" --pid-file="$d/munge/munged.pid" \
    --log-file="$d/log/munged.log" --seed-file="$d/munge/munged.seed" 2>>"$d/log/munged.err" &
  cluster_daemons+=($!)
  local deadline=$((SECONDS + 60))
  until [[ -S $d/munge/munge.socket ]]; do
    ((SECONDS < deadline)) || { cluster_say "munged did not start: $(tail -5 "$d/log/munged.log" "$d/log/munged.err" 2>&1)"; return 1; }
    sleep 0.1
  done
  node_enter_line 1
  setpriv --pdeathsig KILL "${node_enter[@]}" slurmctld -D -c -f "$d/slurm.conf" 2>>"$d/log/slurmctld.err" &
  cluster_daemons+=($!)
  for ((n = 1; n <= cluster_nodes; n++)); do
    node_enter_line "$n"
    setpriv --pdeathsig KILL "${node_enter[@]}" slurmd -D -f "$d/slurm.conf" 2>>"$d/log/slurmd-node$n.err" &
    cluster_daemons+=($!)
  done
  # Up when every node is idle.
  until [[ $(on_node 1 sinfo -h -o '%T %D' 2>/dev/null) == "idle $cluster_nodes" ]]; do
    ((SECONDS < deadline)) || {
      cluster_say "the nodes did not come up: $(on_node 1 sinfo 2>&1)"
      tail -5 "$d"/log/*.log >&2
      return 1
    }
    sleep 0.2
  done
}

# Every process in the cluster's namespaces (job steps, slurmstepd, anything a job left behind).
cluster_processes() {
  local nets=() pid ns
  for pid in "${cluster_holders[@]}"; do nets+=("$(readlink "/proc/$pid/ns/net" 2>/dev/null)"); done
  for dir in /proc/[0-9]*; do
    pid=${dir#/proc/}
    ns=$(readlink "$dir/ns/net" 2>/dev/null) || continue
    for net in "${nets[@]}"; do [[ -n $net && $ns == "$net" ]] && echo "$pid"; done
  done
}

cluster_stop() {
  ((${#cluster_holders[@]})) || return 0
  if ((${#cluster_daemons[@]} > 1)); then
    on_node 1 scancel --quiet --full --partition=troupe 2>/dev/null || true
    local deadline=$((SECONDS + 20))
    while [[ -n $(on_node 1 squeue -h 2>/dev/null) ]] && ((SECONDS < deadline)); do sleep 0.2; done
  fi
  local pid
  for ((i = ${#cluster_daemons[@]} - 1; i >= 0; i--)); do kill "${cluster_daemons[$i]}" 2>/dev/null || true; done
  for pid in "${cluster_daemons[@]}"; do wait "$pid" 2>/dev/null || true; done
  local left
  left=$(cluster_processes | grep -vxF -f <(printf '%s\n' "${cluster_holders[@]}") || true)
  if [[ -n $left ]]; then kill -9 $left 2>/dev/null || true; fi
  kill "${cluster_holders[@]}" 2>/dev/null || true
  wait "${cluster_holders[@]}" 2>/dev/null || true
  if [[ -n $cluster_watchdog ]]; then kill "$cluster_watchdog" 2>/dev/null || true; fi
  cluster_holders=() cluster_daemons=() cluster_watchdog=
}
