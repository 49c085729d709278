"""What the pipeline scripts share (docs/architecture.md, "Conventions"): one error path, one atomic
write and one way to run an external program.

- `fail(message, code=2)`: `<script>: error: <message>` on stderr and exit `code` (2: bad input,
  as the tools; 1: a failure of something the script ran, e.g. gnuplot).
- `main_guard(main)`: runs a script's main so that an unexpected OSError (a full disk, a vanished
  folder) or a failing external program ends in one such line and exit 1, never a traceback.
- `write_atomic(path, text)`: the file appears complete or not at all (temporary name, then
  rename), like the tools' outputs (docs/architecture.md, "Conventions").
- `run(command, what)`: an external program; a missing program or a non-zero exit fails with
  exit 1 naming it and the last line of its stderr.
- `run_measured(command)`: an external program whose exit code the caller judges, with its wall
  and CPU time; `error_line(stderr)` its reason.
"""
import json
import os
import resource
import subprocess
import sys
import time


class ScriptError(Exception):
    """A failure that ends the script with `<script>: error: <message>` and exit `code`."""

    def __init__(self, message, code=1):
        super().__init__(message)
        self.code = code


def script_name():
    return os.path.basename(sys.argv[0]) or "script"


def fail(message, code=2):
    print(f"{script_name()}: error: {message}", file=sys.stderr)
    sys.exit(code)


def main_guard(main):
    """Run main(sys.argv) and exit with its return value (None: 0); errors as in the module doc."""
    try:
        code = main(sys.argv)
    except ScriptError as e:
        fail(str(e), e.code)
    except OSError as e:
        fail(f"{e.filename + ': ' if getattr(e, 'filename', None) else ''}{e.strerror or e}", 1)
    except KeyboardInterrupt:
        sys.exit(130)
    sys.exit(code or 0)


def read_json(path, what=""):
    """The parsed file; a missing, unreadable or invalid file fails naming it (and `what` it is)."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read{' ' + what if what else ''}: {e}")


def write_atomic(path, text, mode="w"):
    """Write text (or bytes with mode "wb") to path under a temporary name, then rename it."""
    temp = f"{path}.tmp.{os.getpid()}"
    try:
        with open(temp, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as f:
            f.write(text)
        os.replace(temp, path)
    except BaseException:
        if os.path.exists(temp):
            os.remove(temp)
        raise


def write_json_atomic(path, value):
    write_atomic(path, json.dumps(value, indent=1) + "\n")


def run(command, what=None, **kwargs):
    """subprocess.run(command, text=True, stderr captured unless given); ScriptError when it cannot
    start or exits non-zero (the message names `what` or the program and its last stderr line)."""
    kwargs.setdefault("stderr", subprocess.PIPE)
    try:
        proc = subprocess.run(command, text=True, check=False, **kwargs)
    except FileNotFoundError:
        raise ScriptError(f"{command[0]}: no such program (is it installed? scripts/install-deps)") from None
    if proc.returncode != 0:
        last = (proc.stderr or "").strip().splitlines()[-1:] if isinstance(proc.stderr, str) else []
        raise ScriptError(f"{what or command[0]} failed (exit {proc.returncode})"
                          f"{': ' + last[0] if last else ''}")
    return proc


def run_measured(command, missing=""):
    """(proc, wall seconds, CPU seconds) of subprocess.run(command, text=True, stdout and stderr
    captured) whatever its exit code; the CPU time is user + system of the finished children.
    ScriptError when it cannot start ("<program>: no such program", then `missing`)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    try:
        proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=False)
    except FileNotFoundError:
        raise ScriptError(f"{command[0]}: no such program{missing}") from None
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return proc, wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def error_line(stderr):
    """The last line of a program's stderr that holds "error:", else its last line ("" if none)."""
    lines = stderr.strip().splitlines()
    return ([l for l in lines if "error:" in l] or lines[-1:] or [""])[-1]
