"""tendon: analysis and synthesis of open-ended tendon routings.

A thin Python layer over the Rust crates tendon-core and tendon-synth. Arrays go in and come
out as numpy arrays; bad input raises ``ValueError`` with the same message as the CLI.
"""

from . import _tendon
from ._tendon import *  # noqa: F401,F403

__all__ = [name for name in dir(_tendon) if not name.startswith("_")]
__version__ = "0.1.0"
