"""What the pipeline scripts share: the error exit of the tools (DESIGN §2: `<script>: error: …`
on stderr, exit 2) and reading a JSON file with that error."""
import json
import os
import sys


def fail(message):
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_json(path, what=""):
    """The parsed file; a missing, unreadable or invalid file fails naming it (and `what` it is)."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read{' ' + what if what else ''}: {e}")
