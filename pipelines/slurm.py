#!/usr/bin/python3
"""slurm.py [--wait] [--dry-run] [--body OPTS] [--case OPTS] [--analysis OPTS] [--all OPTS] -- VAR=VALUE...

The sweep of Makefile.workflow as SLURM jobs (docs/cluster.md), called by
`make -f Makefile.workflow slurm`. VAR=VALUE... are the make variables of the sweep (SCENE,
SCENE_FILE, RESULTS, BIN, SEEDS, …), handed unchanged to every job, so the jobs write exactly the
results/ tree of a local run. It asks make which bodies (one per seed) and runs (case × seed) the
sweep has and which of them are not up to date (the steps `make -n` would run), then submits:

1. `dembreak-bodies`: a job array, one task per body still to pack and bond;
2. `dembreak-cases`: a job array, one task per run still to simulate and analyse (afterok 1);
3. `dembreak-analysis`: statistics, master curve, figures and report (afterok 2), which
   SLURM cancels if a task of 1 or 2 failed (--kill-on-invalid-dep=yes).

Each task is `make <its target>` (pipelines/slurm-task.sh): the tools write atomically, so a
failed, killed or pre-empted task leaves nothing make takes as done, and the next submission
(the same command) submits only the runs still missing. Tasks are requeued on pre-emption
(--requeue). --body/--case/--analysis add sbatch options to one kind of job, --all to every job
(e.g. --partition, --account); the defaults ask for what docs/cluster.md measured. --wait: wait
until every job has left the queue and exit 1 unless all completed. --dry-run: print the sbatch
commands without submitting. Errors: `slurm.py: error: …`, exit 2 for bad arguments, 1 when
sbatch or a job fails (jobs already submitted by this call are cancelled when a later sbatch fails).
"""
import os
import shlex
import subprocess
import sys
import time

from script_io import ScriptError, fail, main_guard, run, write_atomic

PIPELINES = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(PIPELINES)


def make(variables, *goals):
    command = ["make", "--no-print-directory", "-f", "Makefile.workflow"] + variables + list(goals)
    return run(command, what="make " + " ".join(goals), cwd=ROOT, stdout=subprocess.PIPE).stdout


def variable(variables, name, default=None):
    for v in variables:
        if v.startswith(name + "="):
            return v.split("=", 1)[1]
    return default


def sbatch(options, command, dry_run, submitted):
    line = ["sbatch", "--parsable"] + options + command
    print("+ " + " ".join(shlex.quote(w) for w in line), flush=True)
    if dry_run:
        return f"<{options[options.index('--job-name') + 1] if '--job-name' in options else 'job'}>"
    try:
        proc = run(line, what="sbatch", cwd=ROOT, stdout=subprocess.PIPE)
    except ScriptError:
        if submitted:
            subprocess.run(["scancel"] + submitted, check=False)
            print(f"slurm.py: cancelled the jobs submitted before: {' '.join(submitted)}", file=sys.stderr)
        raise
    job = proc.stdout.strip().split(";")[0]
    submitted.append(job)
    return job


def job_states(jobs):
    """{job id: [state of each task]} of the jobs still known to the controller."""
    proc = subprocess.run(["scontrol", "-o", "show", "job"], stdout=subprocess.PIPE,
                          stderr=subprocess.DEVNULL, text=True, check=False)
    states = {}
    for line in proc.stdout.splitlines():
        fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
        job = fields.get("ArrayJobId") or fields.get("JobId")
        if job in jobs:
            states.setdefault(job, []).append(fields.get("JobState", "?"))
    return states


def wait(jobs, poll=2.0):
    finished = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED",
                "BOOT_FAIL", "DEADLINE"}
    last = None
    while True:
        states = job_states(jobs)
        flat = [s for j in jobs for s in states.get(j, [])]
        summary = ", ".join(f"{j}: {'/'.join(sorted(set(states.get(j, ['gone']))))}" for j in jobs)
        if summary != last:
            print(f"slurm: {summary}", flush=True)
            last = summary
        if flat and all(s in finished for s in flat) or not flat:
            return states
        time.sleep(poll)


def main(argv):
    opts = {"--body": [], "--case": [], "--analysis": [], "--all": []}
    flags = set()
    args = argv[1:]
    if "--" not in args:
        fail("usage: slurm.py [--wait] [--dry-run] [--body|--case|--analysis|--all OPTS] -- VAR=VALUE...")
    k = args.index("--")
    head, variables = args[:k], args[k + 1:]
    i = 0
    while i < len(head):
        if head[i] in ("--wait", "--dry-run"):
            flags.add(head[i])
            i += 1
        elif head[i] in opts and i + 1 < len(head):
            opts[head[i]] += shlex.split(head[i + 1])
            i += 2
        else:
            fail(f"{head[i]}: unknown option or missing value")
    for v in variables:
        if "=" not in v:
            fail(f"{v}: not a make variable assignment VAR=VALUE")
    dry = "--dry-run" in flags
    results = variable(variables, "RESULTS")
    threads = variable(variables, "THREADS", "1")
    if not results or not variable(variables, "BIN"):
        fail("RESULTS=… and BIN=… are needed (make -f Makefile.workflow slurm sets them)")
    if not threads.isdigit() or int(threads) < 1:
        fail(f"THREADS: must be a positive integer, got {threads!r}")

    listing = make(variables, "dag-list").split("\n")
    bodies = [l.split(" ", 1)[1] for l in listing if l.startswith("body ")]
    runs = [l.split(" ", 1)[1] for l in listing if l.startswith("run ")]
    if not bodies or not runs:
        raise ScriptError("make dag-list: no bodies or runs (is the scene's sweep empty?)")
    # What is not up to date: the outputs of the steps `make -n dag-sweep` would run (one make for
    # the whole sweep; each step's command line is `timed.py OUTPUT …`, pipelines/pipeline.mk).
    steps = make(variables, "-n", "dag-sweep").split("\n")
    outputs = {os.path.normpath(l.split("timed.py ", 1)[1].split()[0]) for l in steps if "timed.py " in l}
    dirs = {os.path.dirname(o) for o in outputs}
    todo_bodies = [b + "/assembly.h5" for b in bodies if os.path.normpath(b) in dirs
                   and any(os.path.basename(o) in ("packing.h5", "assembly.h5") for o in outputs
                           if os.path.dirname(o) == os.path.normpath(b))]
    todo_runs = [r + "/psd.json" for r in runs if os.path.normpath(r) in dirs]
    print(f"slurm: {len(bodies)} bodies ({len(todo_bodies)} to make), {len(runs)} runs ({len(todo_runs)} to make)")

    logs = os.path.join(results, "slurm")
    os.makedirs(logs, exist_ok=True)
    stamp = time.strftime("%Y%m%dT%H%M%S")
    task = [os.path.join(PIPELINES, "slurm-task.sh")]
    common = ["--chdir", ROOT, "--requeue", "--open-mode=append", "--kill-on-invalid-dep=yes"] + opts["--all"]
    submitted, after = [], []

    def array(name, targets, options):
        path = os.path.abspath(os.path.join(logs, f"{name}-{stamp}.txt"))
        write_atomic(path, "".join(t + "\n" for t in targets))
        dep = ["--dependency=afterok:" + ":".join(after)] if after else []
        return sbatch(common + dep + ["--job-name", f"dembreak-{name}", f"--array=0-{len(targets) - 1}",
                                      "--output", os.path.join(logs, f"{name}-%A_%a.out")] + options,
                      task + ["@" + path] + variables, dry, submitted)

    if todo_bodies:
        after = [array("bodies", todo_bodies, ["--cpus-per-task=1", "--mem=2G", "--time=00:30:00"] + opts["--body"])]
    if todo_runs:
        after = [array("cases", todo_runs, [f"--cpus-per-task={threads}", "--mem=2G", "--time=01:00:00"]
                       + opts["--case"])]
    dep = ["--dependency=afterok:" + ":".join(after)] if after else []
    analysis = sbatch(common + dep + ["--job-name", "dembreak-analysis", "--output", os.path.join(logs, "analysis-%j.out"),
                                      "--cpus-per-task=1", "--mem=2G", "--time=00:30:00"] + opts["--analysis"],
                      task + ["dag-report"] + variables, dry, submitted)
    if dry:
        print("slurm: dry run: nothing submitted")
        return 0
    print(f"slurm: submitted {' '.join(submitted)}; logs in {logs}/; the report will be {results}/report.md. "
          "If a task fails, the analysis job is cancelled: run the same command again to submit only the runs "
          "still missing.")
    if "--wait" in flags and not dry:
        states = wait(submitted)
        bad = {j: states.get(j, ["no longer known to slurmctld"]) for j in submitted
               if any(x != "COMPLETED" for x in states.get(j, ["?"]))}
        if bad:
            raise ScriptError("jobs did not complete: " + ", ".join(f"{j} ({'/'.join(sorted(set(s)))})"
                                                                     for j, s in bad.items())
                              + f"; logs in {logs}/; run the same command again to resubmit what is missing")
        print(f"slurm: every job completed; report {results}/report.md")
    return 0


if __name__ == "__main__":
    main_guard(main)
