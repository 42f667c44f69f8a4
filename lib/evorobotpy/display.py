"""Is there a screen to open windows on? (Else the tools save images or record frames.)"""
import os
import sys


def available() -> bool:
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
