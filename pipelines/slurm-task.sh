#!/bin/bash
# slurm-task.sh TARGET|@LIST VAR=VALUE...: one SLURM job of pipelines/slurm.py (docs/cluster.md).
# @LIST: a job-array task, whose target is line SLURM_ARRAY_TASK_ID + 1 of LIST; else TARGET itself.
# Runs `make -f Makefile.workflow VAR=VALUE... THREADS=<cpus of the task> TARGET` in the
# repository (the job's --chdir), so the task writes the same files as a local make, atomically.
set -euo pipefail
if [ $# -lt 1 ]; then echo "slurm-task.sh: error: usage: slurm-task.sh TARGET|@LIST VAR=VALUE..." >&2; exit 2; fi
target=$1; shift
if [ "${target#@}" != "$target" ]; then
  list=${target#@}
  if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then echo "slurm-task.sh: error: $list: not run as an array task" >&2; exit 2; fi
  target=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$list")
  if [ -z "$target" ]; then echo "slurm-task.sh: error: $list: no line $((SLURM_ARRAY_TASK_ID + 1))" >&2; exit 2; fi
fi
echo "slurm-task.sh: job ${SLURM_JOB_ID:-?} task ${SLURM_ARRAY_TASK_ID:--} on $(hostname): make $target" >&2
exec make --no-print-directory -f Makefile.workflow "$@" THREADS="${SLURM_CPUS_PER_TASK:-1}" "$target"
