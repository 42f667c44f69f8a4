"""The one exception type for mistakes a user can fix (bad flags, .ini options, files).

es.py catches it once and prints its message as a single line on stderr, exit status 2.
"""


class UsageError(Exception):
    """A problem with the user's input, explained in one line."""


def run_script(main, name: str, catch=(UsageError,), on_interrupt: str = "interrupted") -> None:
    """Run a command-line script's main(argv): its mistakes become one line on stderr
    and exit status 2, never a traceback; Ctrl-C exits with status 130."""
    import sys
    try:
        sys.exit(main(sys.argv[1:]))
    except catch as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print(f"{name}: {on_interrupt}", file=sys.stderr)
        sys.exit(130)
