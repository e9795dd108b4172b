"""The package imports and exposes its version."""

import tendon


def test_imports():
    assert tendon.__version__ == "0.1.0"
