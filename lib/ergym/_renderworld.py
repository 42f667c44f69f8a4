"""The toolkit's drawing code for the environments' render(): evorobotpy.renderworld.

Imported when an environment first renders, so making and stepping one never loads it.
"""
import importlib


def load_renderworld():
    """The evorobotpy.renderworld module."""
    return importlib.import_module("evorobotpy.renderworld")
