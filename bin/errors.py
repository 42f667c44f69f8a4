"""The one exception type for mistakes a user can fix (bad flags, .ini options, files).

es.py catches it once and prints its message as a single line on stderr, exit status 2.
"""


class UsageError(Exception):
    """A problem with the user's input, explained in one line."""
