#!/usr/bin/python3
"""timed.py OUTPUT COMMAND...: run one step of the DAG, echo it, and record what it cost.

The command (the tool, wrapped in $(LAUNCH)) runs with stdin/stderr inherited; its stdout (the
tool's one-line summary) is echoed. Only when it succeeds is the sidecar `<OUTPUT minus its
extension>.time.json` written, atomically: {"command", "wall_seconds", "cpu_seconds", "summary"}.
cpu_seconds is user + system time of the command's process tree (of the launcher only, under a
remote launcher such as srun). The report sums these into the sweep's cost. Exit code: the
command's (128 + signal when it was killed), so make sees every failure.
"""
import json
import os
import resource
import subprocess
import sys
import time


def main(argv):
    if len(argv) < 3:
        print("timed.py: error: usage: timed.py OUTPUT COMMAND...", file=sys.stderr)
        return 2
    output, command = argv[1], argv[2:]
    print("+ " + " ".join(command), flush=True)
    start = time.monotonic()
    try:
        proc = subprocess.run(command, stdout=subprocess.PIPE, text=True, check=False)
    except FileNotFoundError:
        print(f"timed.py: error: {command[0]}: no such program", file=sys.stderr)
        return 127
    except KeyboardInterrupt:
        return 130
    wall = time.monotonic() - start
    sys.stdout.write(proc.stdout)
    sys.stdout.flush()
    if proc.returncode != 0:
        return proc.returncode if proc.returncode > 0 else 128 - proc.returncode
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    record = {"command": command, "wall_seconds": round(wall, 3),
              "cpu_seconds": round(usage.ru_utime + usage.ru_stime, 3),
              "summary": proc.stdout.strip()}
    sidecar = os.path.splitext(output)[0] + ".time.json"
    temp = f"{sidecar}.tmp.{os.getpid()}"
    with open(temp, "w", encoding="utf-8") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
    os.replace(temp, sidecar)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
