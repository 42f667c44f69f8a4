"""How the user started a command-line tool, so that its usage and error lines name it the
way it was typed: `es.py` (bin/es.py), `evorobotpy` or `evorobotpy-plotstat` (the
installed commands), `python -m evorobotpy` or `python -m evorobotpy.plotstat`.

Every tool has the same three ways in: its script in bin/ (`python3 ../bin/plotstat.py`,
the guide's lines), its installed command (pyproject.toml's [project.scripts]) and its
module (`python -m evorobotpy.plotstat`); the module docstrings write the first, and
`usage` rewrites it into the one used.
"""
import os
import re
import sys

PACKAGE = os.path.dirname(os.path.realpath(__file__))


def program_name(script: str) -> str:
    """The command as error lines name it. `script` is the tool's script in bin/
    (e.g. "es.py"), the name used when another program runs the tool's code (python -c,
    pytest, an application of one's own)."""
    argv0 = sys.argv[0] if sys.argv else ""
    if argv0 in ("", "-c", "-m"):
        return script
    path = os.path.realpath(argv0)
    if os.path.dirname(path) == PACKAGE:          # python -m evorobotpy[.tool]
        module = os.path.splitext(os.path.basename(path))[0]
        return "python -m evorobotpy" if module == "__main__" else f"python -m evorobotpy.{module}"
    name = os.path.basename(argv0)
    return name if name == script or name.startswith("evorobotpy") else script


def command_line(script: str) -> str:
    """The command as a user types it again: a script with the interpreter and the path
    it was given (`python3 ../bin/es.py`), an installed command or module as named."""
    name = program_name(script)
    if name == script and os.path.basename(sys.argv[0] if sys.argv else "") == script:
        return f"python3 {sys.argv[0]}"
    return name


def usage(doc: str, script: str) -> str:
    """`doc` with its `python3 ../bin/<script>` commands written as the tool was started,
    the comments after them kept in their column where the new command leaves room."""
    old = f"python3 ../bin/{script}"
    new = command_line(script)
    if new == old:
        return doc
    lines = []
    for line in doc.split("\n"):
        if old in line:
            line = line.replace(old, new, 1)
            end = line.index(new) + len(new)
            # a gap of 3 spaces or more before a comment: shrink or widen it by the shift
            gap = re.search(r"\S( {3,})\S", line[end - 1:])
            if gap:
                start = end - 1 + gap.start(1)
                width = max(2, len(gap.group(1)) - (len(new) - len(old)))
                line = line[:start] + " " * width + line[start + len(gap.group(1)):]
        lines.append(line)
    return "\n".join(lines)
