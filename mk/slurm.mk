# Batches on Slurm (gp-batch --slurm, share/sh/gp-slurm.sh): its test starts
# a single-node Slurm of its own, so the daemons are needed as well as the
# client commands.

DEBS += slurm-wlm munge
