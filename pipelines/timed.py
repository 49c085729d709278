#!/usr/bin/python3
"""timed.py OUTPUT COMMAND...: run one step of the DAG, echo it, and record what it cost.

The command (the tool, wrapped in $(LAUNCH)) runs with stderr inherited and stdin from /dev/null
(no tool reads it, and a launcher such as srun would otherwise forward the terminal to the task,
or stop a background make on reading it); its stdout (the tool's one-line summary) is echoed. Only
when it succeeds is the sidecar `<OUTPUT minus its extension>.time.json` written, atomically:
{"command", "wall_seconds", "cpu_seconds", "max_rss_mb", "summary"}. cpu_seconds is user + system
time of the command's process tree and max_rss_mb its largest resident set (of the launcher only,
under a remote launcher such as srun). The report sums these into the sweep's cost. When the
command fails: `timed.py: error: OUTPUT not made: COMMAND[0] exited with N` (or was killed by
signal N) and the command's exit code (128 + signal when it was killed), so make stops there.
"""
import os
import resource
import subprocess
import sys
import time

from script_io import write_json_atomic


def main(argv):
    if len(argv) < 3:
        print("timed.py: error: usage: timed.py OUTPUT COMMAND...", file=sys.stderr)
        return 2
    output, command = argv[1], argv[2:]
    print("+ " + " ".join(command), flush=True)
    start = time.monotonic()
    try:
        proc = subprocess.run(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, text=True, check=False)
    except FileNotFoundError:
        print(f"timed.py: error: {output} not made: {command[0]}: no such program", file=sys.stderr)
        return 127
    except PermissionError:
        print(f"timed.py: error: {output} not made: {command[0]}: not executable", file=sys.stderr)
        return 126
    except KeyboardInterrupt:
        return 130
    wall = time.monotonic() - start
    sys.stdout.write(proc.stdout)
    sys.stdout.flush()
    if proc.returncode != 0:
        how = (f"was killed by signal {-proc.returncode}" if proc.returncode < 0 else
               f"exited with {proc.returncode}")
        print(f"timed.py: error: {output} not made: {command[0]} {how}", file=sys.stderr)
        return proc.returncode if proc.returncode > 0 else 128 - proc.returncode
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    record = {"command": command, "wall_seconds": round(wall, 3),
              "cpu_seconds": round(usage.ru_utime + usage.ru_stime, 3),
              "max_rss_mb": round(usage.ru_maxrss / 1024, 1),
              "summary": proc.stdout.strip()}
    write_json_atomic(os.path.splitext(output)[0] + ".time.json", record)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
