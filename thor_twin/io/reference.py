"""Reading the synthetic reference test library (``bags/reference``): its ``manifest.yaml`` and
the bag of a matrix test. :mod:`thor_twin.reference_library` builds it (``thor-twin reference``).
"""
from __future__ import annotations

from pathlib import Path

import yaml

from ..errors import OutputError
from .bag import read_test_bag


def load_manifest(folder=None) -> dict:
    """The reference library's manifest (``bags/reference/manifest.yaml``)."""
    from ..paths import reference_dir

    folder = Path(folder) if folder is not None else reference_dir()
    path = folder / "manifest.yaml"
    if not path.is_file():
        raise OutputError(f"{path}: no reference manifest; run thor-twin reference")
    return yaml.safe_load(path.read_text())


def load_reference(test: str, folder=None):
    """The reference bag of a matrix test as a TestRecord."""
    from ..errors import UnknownNameError
    from ..paths import reference_dir

    folder = Path(folder) if folder is not None else reference_dir()
    manifest = load_manifest(folder)
    for entry in manifest["bags"]:
        if entry["test"] == test:
            return read_test_bag(folder / entry["bag"])
    raise UnknownNameError(f"no reference bag for test {test!r} (library has "
                           f"{', '.join(e['test'] for e in manifest['bags'])})")
