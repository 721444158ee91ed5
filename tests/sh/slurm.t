#!/bin/sh
# gp-batch --slurm against a real single-node Slurm that this test starts:
# munged, slurmctld and slurmd with a private key, config, ports and state
# under the test's directory.  A 3-run batch is submitted as a job array,
# one task is cancelled mid-run and resubmitted, and the finished batch must
# hold the bytes of the same batch run locally.  The daemons are stopped by
# the pids in their pid files.  Where slurmd cannot start, the test says why
# and skips.
. tests/sh/tap.sh
C=$S/configs/biped-feet.cfg
export GP_DATA_ROOT="$T/root"
Q=$T/slurm
mkdir -p "$Q/munge" "$Q/state" "$Q/spool" "$Q/log" "$Q/run" && chmod 700 "$Q" "$Q/munge"
export SLURM_CONF="$Q/slurm.conf"

stop_daemons() {
	# Nothing of ours may outlive the test: jobs first, then the daemons.
	if [ -s "$Q/run/slurmctld.pid" ]; then
		scancel --full -u "$(id -un)" 2>/dev/null
	fi
	for d in slurmd slurmctld munged; do
		p=$(cat "$Q/run/$d.pid" 2>/dev/null)
		[ -n "$p" ] && kill "$p" 2>/dev/null
	done
	for d in slurmd slurmctld munged; do
		p=$(cat "$Q/run/$d.pid" 2>/dev/null)
		i=0
		while [ -n "$p" ] && kill -0 "$p" 2>/dev/null && [ "$i" -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
		# A pid file of a daemon that is gone is nobody's to stop later.
		[ -n "$p" ] && ! kill -0 "$p" 2>/dev/null && rm -f "$Q/run/$d.pid"
	done
}
trap 'stop_daemons; [ -n "$KEEP" ] || rm -rf "$T"' EXIT
trap 'exit 130' INT TERM

skip_all() {
	echo "1..0 # SKIP $*"
	exit 0
}

for p in mungekey munged slurmctld slurmd sbatch squeue scancel; do
	command -v "$p" >/dev/null 2>&1 || PATH=$PATH:/usr/sbin command -v "$p" >/dev/null 2>&1 ||
		skip_all "no $p (Debian packages slurm-wlm and munge; make deps installs them)"
done
PATH=$PATH:/usr/sbin
user=$(id -un)
host=$(hostname -s)
# Two ports nobody listens on.
set -- $(python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("", 0))
print(*[x.getsockname()[1] for x in s])')
cat >"$SLURM_CONF" <<EOF
ClusterName=gptest
SlurmctldHost=$host
SlurmctldPort=$1
SlurmdPort=$2
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$Q/munge/socket
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$Q/state
SlurmdSpoolDir=$Q/spool
SlurmctldPidFile=$Q/run/slurmctld.pid
SlurmdPidFile=$Q/run/slurmd.pid
SlurmctldLogFile=$Q/log/slurmctld.log
SlurmdLogFile=$Q/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
MinJobAge=2
KillWait=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=gp Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
# A test killed with SIGKILL runs no trap: a keeper in a session of its own
# (out of reach of a kill of the test's process group) stops the daemons
# once the test is gone.  After a normal end it finds no pid files.
setsid sh -c 'while kill -0 "$1" 2>/dev/null; do sleep 1; done
	[ -s "$2/run/slurmctld.pid" ] && scancel --full -u "$(id -un)" 2>/dev/null
	for d in slurmd slurmctld munged; do
		p=$(cat "$2/run/$d.pid" 2>/dev/null) && [ -n "$p" ] && kill "$p" 2>/dev/null
	done' keeper "$$" "$Q" </dev/null >/dev/null 2>&1 &
mungekey -c -k "$Q/munge/munge.key" >/dev/null 2>"$Q/log/mungekey.log" ||
	skip_all "mungekey cannot make a key: $(head -c 200 "$Q/log/mungekey.log")"
munged --force -S "$Q/munge/socket" --key-file="$Q/munge/munge.key" --log-file="$Q/log/munged.log" \
	--pid-file="$Q/run/munged.pid" --seed-file="$Q/munge/seed" 2>"$Q/log/munged.err" ||
	skip_all "munged cannot start: $(tail -n 1 "$Q/log/munged.log" "$Q/log/munged.err" 2>/dev/null | tr '\n' ' ' | head -c 300)"
slurmctld 2>"$Q/log/slurmctld.err" ||
	skip_all "slurmctld cannot start: $(tail -n 2 "$Q/log/slurmctld.log" "$Q/log/slurmctld.err" 2>/dev/null | tr '\n' ' ' | head -c 300)"
slurmd 2>"$Q/log/slurmd.err" ||
	skip_all "slurmd cannot start: $(tail -n 2 "$Q/log/slurmd.log" "$Q/log/slurmd.err" 2>/dev/null | tr '\n' ' ' | head -c 300)"
i=0
until sinfo -h -o %t 2>/dev/null | grep -q idle; do
	i=$((i + 1))
	[ "$i" -lt 100 ] ||
		skip_all "slurmd started but the node never became idle: $(grep -h -i error "$Q/log/slurmd.log" "$Q/log/slurmctld.log" 2>/dev/null | tail -n 2 | tr '\n' ' ' | head -c 300)"
	sleep 0.1
done
ok "a single-node Slurm runs here (slurmctld + slurmd on $host, $(nproc) CPUs)"

# wait_for SECONDS COMMAND...: polls until the command succeeds.
wait_for() {
	_limit=$(($1 * 10))
	shift
	_i=0
	until "$@" >/dev/null 2>&1; do
		_i=$((_i + 1))
		[ "$_i" -lt "$_limit" ] || return 1
		sleep 0.1
	done
}
queue_empty() { [ -z "$(squeue -h -u "$user" -o %i)" ]; }
gen_of() { sed -n '1s/.*(gen \([0-9][0-9]*\)).*/\1/p' "$1/syntax/text/population.sx" 2>/dev/null; }
past_gen() { g=$(gen_of "$1"); [ -n "$g" ] && [ "$g" -ge "$2" ]; }

addr=lab:dev:evolution:feet
# Physics runs, long enough that a task is still running when the test
# cancels or requeues it (about 0.1 s a generation here; a served quartic
# run can end in under a second, before the test gets to it).
gens=60
small="--population=10 --maxSteps=300 --generations=$gens"
base=$GP_DATA_ROOT/lab/dev/evolution/feet
sb=$base/batch-001 lb=$base/batch-002

# The batch on Slurm: one array of three tasks, and a job to finish it.
job=$("$B/gp-batch" -c "$C" -n 3 -s 5 -d "on slurm" $small --slurm --job-name=gp-test "$addr.batch-001" 2>"$T/submit.err")
check "gp-batch --slurm submits and prints the array's job id (got '$job')" test -n "$job" -a -z "$(printf '%s' "$job" | tr -d 0-9)"
check "the submission is recorded with its runs" grep -q "^array $job runs 1-3 " "$sb/data/raw/text/slurm-jobs.txt"
check "and a finishing job after the array" grep -q "^finish [0-9]* after $job\$" "$sb/data/raw/text/slurm-jobs.txt"
check "the user's sbatch options reach sbatch" sh -c "squeue -h -u '$user' -o %j | grep -qx gp-test"
wait_for 30 past_gen "$sb/run-002" 3
check "task 2 runs and checkpoints" past_gen "$sb/run-002" 3
scancel "${job}_2"
# Task 1 requeued mid-run (as on a preemption or a node failure) starts again
# and resumes from its checkpoint.
requeued_at=$(gen_of "$sb/run-001")
head -n "${requeued_at:-0}" "$sb/run-001/raw/text/log.txt" >"$T/log.requeued"
scontrol requeue "${job}_1" 2>"$T/requeue.err"
check "task 1 can be requeued mid-run (at generation $requeued_at)" test $? -eq 0 -a "${requeued_at:-0}" -gt 0
# Slurm holds a requeued job back for two minutes; the test does not wait.
pending() { [ "$(squeue -h -j "$1" -o %t)" = PD ]; }
wait_for 10 pending "${job}_1" && scontrol update JobId="${job}_1" StartTime=now
wait_for 120 queue_empty
check "the array and its finishing job end" queue_empty
check "the cancelled run did not finish" test ! -e "$sb/run-002/syntax/text/final.sx"
head -n "${requeued_at:-0}" "$sb/run-001/raw/text/log.txt" | cmp -s - "$T/log.requeued"
check "the requeued run resumed after generation $requeued_at and finished" test $? -eq 0 -a -s "$sb/run-001/syntax/text/final.sx"
check "the other runs did" test -s "$sb/run-001/syntax/text/final.sx" -a -s "$sb/run-003/syntax/text/final.sx"
check "the finishing job wrote the summary" test -s "$sb/data/statistics/text/summary.txt"
check "and named the unfinished run" grep -q "failed: run-002" "$sb"/data/raw/text/slurm-[0-9]*.txt
cancelled_at=$(gen_of "$sb/run-002")
head -n "$cancelled_at" "$sb/run-002/raw/text/log.txt" >"$T/log.cancelled"

# Resubmitted, only the unfinished run goes, and it resumes.
"$B/gp-batch" --slurm --wait "$addr.batch-001" >"$T/resubmit.out" 2>"$T/resubmit.err"
check "resubmitted with --wait, gp-batch exits 0 once the batch is done" test $? -eq 0
check "the resubmission is of run 2 alone" grep -q "^array [0-9]* runs 2 " "$sb/data/raw/text/slurm-jobs.txt"
head -n "$cancelled_at" "$sb/run-002/raw/text/log.txt" | cmp -s - "$T/log.cancelled"
check "run 2 resumed after generation $cancelled_at: its log keeps the lines (and timings) from before" test $? -eq 0
check "and goes on to generation $gens" grep -q "^generation $gens of $gens" "$sb/run-002/raw/text/log.txt"
check "no error log is left on a finished run" test ! -e "$sb/run-002/raw/text/errors.txt" -a ! -e "$sb/run-002.err"
fails_with 0 "no run to submit" "a finished batch has nothing to submit" "$B/gp-batch" --slurm "$addr.batch-001"

# The same batch locally: the same bytes.
"$B/gp-batch" -c "$C" -n 3 -j 2 -s 5 -d "on slurm" $small "$addr.batch-002" 2>/dev/null
check "the local batch finishes" test $? -eq 0
# Beside the timings (log.txt, started.txt) and the locks (which hold the
# pid of a holder killed), a run's config names its batch's character by
# path: that is compared with the batch's name aside.
same=yes
for f in $(cd "$lb" && find . -type f ! -name log.txt ! -name started.txt ! -name '*.lock' ! -name 'summary.txt.*' | sort); do
	case $f in
	*/raw/text/config.cfg)
		sed 's/batch-00[12]/X/' "$sb/$f" >"$T/cfg"
		sed 's/batch-00[12]/X/' "$lb/$f" | cmp -s - "$T/cfg" ;;
	*) cmp -s "$lb/$f" "$sb/$f" ;;
	esac || same="no ($f)"
done
extra=$(cd "$sb" && find . -type f ! -name log.txt ! -name started.txt ! -name 'summary.txt.*' ! -path './data/raw/*' | sort | while read -r f; do
	[ -e "$lb/$f" ] || printf '%s ' "$f"
done)
check "Slurm and local batches hold the same bytes: $same${extra:+; only on Slurm: $extra}" test "$same" = yes -a -z "$extra"
# The Slurm batch has one place more: its jobs' records in data:raw:text.
"$B/pls" "$addr.batch-001:+:+:+" | sed 's/batch-001/X/' | grep -v ':data:raw:text$' >"$T/pls.slurm"
"$B/pls" "$addr.batch-002:+:+:+" | sed 's/batch-002/X/' >"$T/pls.local"
check "pls lists the same places in both" cmp -s "$T/pls.slurm" "$T/pls.local"
python3 - "$GP_DATA_ROOT" >"$T/tui" <<'EOF'
import sys
sys.path.insert(0, "pipeline")
import gprun
for b in ("batch-001", "batch-002"):
    batch = gprun.Batch(sys.argv[1], ("lab", "dev", "evolution", "feet", b))
    print(batch.description, batch.total, batch.runs)
EOF
check "gp-tui reads the same state from both" test "$(sort -u "$T/tui" | wc -l)" -eq 1 -a "$(wc -l <"$T/tui")" -eq 2

# Bad uses.
fails_with 2 "makes the array itself" "an --array of one's own is refused" \
	"$B/gp-batch" -c "$C" -n 2 $small --slurm --array=1-2 "$addr.batch-003"
PATH=/usr/bin:/bin
done_testing
