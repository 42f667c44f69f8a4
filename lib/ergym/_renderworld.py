"""The toolkit's drawing code for the environments' render(): evorobotpy.renderworld.

Imported when an environment first renders, so making and stepping one never loads it.
"""
from types import ModuleType


def load_renderworld() -> ModuleType:
    """The evorobotpy.renderworld module."""
    from evorobotpy import renderworld
    return renderworld
