# gp-batch on Slurm (POSIX sh, sourced by gp-batch; also by the job
# scripts it submits).  A batch is one job array, task k running run k with
# gp-evolve, which resumes from the run's checkpoint whenever the task
# starts again (requeued, or resubmitted by gp-batch --slurm); a second job,
# started when the array ends, files the runs' error logs and writes the
# batch summary as a local gp-batch does.  Every file a task writes is the
# one a local batch writes, so pls, gp-tui and the summary see one layout.
#
# Needs from gp-batch: tool, bindir, share, address, batch, data, conf,
# prog, runs, throttle (the -j given, or empty), slurm_finish (1 for
# --finish) and failed (the file of unfinished runs).

# slurm_option ARG: one of the sbatch options after --slurm, kept quoted in
# $slurm_opts; --wait (sbatch waits for the array) is noted in $slurm_wait.
slurm_option() {
	case $1 in
	--array|--array=*|-a*) usage_error "--slurm makes the array itself: leave out $1 (use -j for a limit)" ;;
	--wait|-W) slurm_wait=1 ;;
	esac
	slurm_opts="$slurm_opts $(shell_quote "$1")"
}

# slurm_in_flight: the run numbers of this batch's tasks that Slurm still
# holds (pending, running, requeued ...), one a line.
slurm_in_flight() {
	[ -s "$data/raw/text/slurm-jobs.txt" ] || return 0
	command -v squeue >/dev/null 2>&1 || return 0
	squeue -h -r -u "$(id -un)" -o '%F %K' 2>/dev/null |
		awk 'NR == FNR { if ($1 == "array") mine[$2] = 1; next } ($1 in mine) && $2 ~ /^[0-9]+$/ { print $2 + 0 }' \
			"$data/raw/text/slurm-jobs.txt" - | sort -un
}

# slurm_finished K: true when run K has its final generation.
slurm_finished() {
	[ -s "$batch/run-$(printf '%03d' "$1")/syntax/text/final.sx" ]
}

# slurm_ranges: the numbers on stdin (ascending) as an array spec, 1-3,5.
slurm_ranges() {
	awk 'function flush() { if (n) out = out (out == "" ? "" : ",") (a == b ? a : a "-" b) }
		{ if (n && $1 == b + 1) b = $1; else { flush(); a = b = $1; n = 1 } }
		END { flush(); print out }'
}

# slurm_unfinished: the names of the runs without their final generation
# appended to $failed, for the epilogue of gp-batch.
slurm_unfinished() {
	k=1
	while [ "$k" -le "$runs" ]; do
		slurm_finished "$k" || echo "run-$(printf '%03d' "$k")" >>"$failed"
		k=$((k + 1))
	done
}

# slurm_batch: submits the batch's unfinished runs (--slurm) or reports
# them (--finish).  Returns only when the epilogue of gp-batch is to run:
# after --finish, or after a submission told to --wait; the unfinished runs
# are then listed in $failed.
slurm_batch() {
	if [ "$slurm_finish" = 1 ]; then
		slurm_unfinished
		return 0
	fi
	command -v sbatch >/dev/null 2>&1 || die "--slurm needs sbatch (Debian package slurm-client) in PATH"
	mkdir -p "$data/raw/text" || die "cannot create $data/raw/text"
	jobs_file=$data/raw/text/slurm-jobs.txt
	busy=$(slurm_in_flight | tr '\n' ' ')
	spec=$(k=1; while [ "$k" -le "$runs" ]; do
		case " $busy" in *" $k "*) ;; *) slurm_finished "$k" || echo "$k" ;; esac
		k=$((k + 1))
	done | slurm_ranges)
	if [ -z "$spec" ]; then
		say "$address: no run to submit (${busy:+runs ${busy% } still queued; }the others are finished)"
		rm -f "$failed"
		exit 0
	fi
	eval "set -- $slurm_opts"
	root=$(data_root)
	cpus='${SLURM_CPUS_PER_TASK:+-j "$SLURM_CPUS_PER_TASK"}'
	# The batch's samples (gp-batch --samples), copied into each run.
	with_samples=
	[ -f "$conf/samples.sx" ] && with_samples="--samples $(shell_quote "$conf/samples.sx")"
	# The task: run k, its gp-evolve started as a local lane starts it.
	# (With --wait, sbatch returns when the array is over, with the
	# array's worst exit status: the job id tells whether it was taken.)
	job=$(sbatch --parsable --array="$spec${throttle:+%$throttle}" --requeue --open-mode=append \
		--job-name="gp-batch:$address" --output="$data/raw/text/slurm-%A_%a.txt" "$@" <<SCRIPT
#!/bin/sh
# gp-batch $address: run k of the batch as task k of this array.
k=\$SLURM_ARRAY_TASK_ID
name=run-\$(printf '%03d' "\$k")
batch=$(shell_quote "$batch")
seed=\$(sed -n "\${k}p" $(shell_quote "$conf/seeds.txt"))
if GP_SHARE=$(shell_quote "$share") $(shell_quote "$prog/gp-evolve") -c $(shell_quote "$conf/run.cfg") -s "\$seed" $cpus $with_samples \\
	"\$batch/\$name" 2>>"\$batch/\$name.err"; then
	rm -f "\$batch/\$name.err" "\$batch/\$name/raw/text/errors.txt"
else
	exit 1
fi
SCRIPT
	)
	job=${job%%;*}
	case $job in ''|*[!0-9]*) die "sbatch did not take the batch${job:+: $job}" ;; esac
	printf 'array %s runs %s submitted %s\n' "$job" "$spec" "$(date '+%H:%M:%S %a, %d %b %Y')" >>"$jobs_file"
	echo "$job"
	progress "submitted $address to Slurm: job $job, runs $spec"
	if [ -n "$slurm_wait" ]; then
		# The array is over: the epilogue of gp-batch runs here, as for
		# a local batch.
		slurm_unfinished
		return 0
	fi
	# The epilogue as a job of its own, once this array and every earlier
	# one still queued are over.
	after=$job
	for j in $(awk '$1 == "array" { print $2 }' "$jobs_file" | sort -u); do
		if [ "$j" != "$job" ] && squeue -h -j "$j" -o %F 2>/dev/null | grep -q .; then
			after="$after:$j"
		fi
	done
	finish=$(sbatch --parsable --dependency="afterany:$after" --kill-on-invalid-dep=yes \
		--job-name="gp-batch:$address:finish" --output="$data/raw/text/slurm-%j.txt" "$@" <<SCRIPT
#!/bin/sh
# gp-batch $address: the batch's summary once its array is over.
GP_DATA_ROOT=$(shell_quote "$root") GP_SHARE=$(shell_quote "$share") exec $(shell_quote "$bindir/gp-batch") --finish $(shell_quote "$address")
SCRIPT
	)
	finish=${finish%%;*}
	case $finish in ''|*[!0-9]*) die "sbatch did not take the finishing job of array $job${finish:+: $finish}" ;; esac
	printf 'finish %s after %s\n' "$finish" "$after" >>"$jobs_file"
	rm -f "$failed"
	exit 0
}
