"""Where thor_twin finds its configuration (msg_configs/) and writes run output (bags/runs/)."""
from __future__ import annotations

import os
from pathlib import Path

from .errors import ConfigError

_PACKAGE_DIR = Path(__file__).resolve().parent
_REPO_ROOT = _PACKAGE_DIR.parent


def repo_root() -> Path | None:
    """The source checkout, when thor_twin runs from one (editable install or in-tree)."""
    return _REPO_ROOT if (_REPO_ROOT / "package.xml").is_file() else None


def config_dir() -> Path:
    """The msg_configs folder: $THOR_TWIN_CONFIG_DIR, the checkout's, the installed package's
    (package data ``thor_twin/msg_configs``: pip install, colcon), or the ament share."""
    env = os.environ.get("THOR_TWIN_CONFIG_DIR")
    if env:
        path = Path(env)
        if not path.is_dir():
            raise ConfigError(f"THOR_TWIN_CONFIG_DIR={env} is not a directory")
        return path
    root = repo_root()
    if root is not None and (root / "msg_configs").is_dir():
        return root / "msg_configs"
    if (_PACKAGE_DIR / "msg_configs").is_dir():
        return _PACKAGE_DIR / "msg_configs"
    try:  # installed by colcon / ament: share/thor_twin/msg_configs
        from ament_index_python.packages import get_package_share_directory

        share = Path(get_package_share_directory("thor_twin")) / "msg_configs"
        if share.is_dir():
            return share
    except Exception:  # noqa: BLE001 - ament index absent or package not registered
        pass
    raise ConfigError("msg_configs not found: set THOR_TWIN_CONFIG_DIR or install thor_twin")


def config_file(name: str) -> Path:
    """A file in msg_configs/, with a clear error when it is missing."""
    path = config_dir() / name
    if not path.is_file():
        raise ConfigError(f"configuration file missing: {path}")
    return path


def runs_dir() -> Path:
    """The git-ignored folder that run output goes to ($THOR_TWIN_RUNS_DIR overrides)."""
    env = os.environ.get("THOR_TWIN_RUNS_DIR")
    if env:
        return Path(env)
    root = repo_root()
    return (root / "bags" / "runs") if root is not None else Path.cwd() / "thor_twin_runs"


def reference_dir() -> Path:
    """The committed reference test library (bags/reference)."""
    root = repo_root()
    if root is None:
        raise ConfigError("the reference library lives in the source checkout (bags/reference)")
    return root / "bags" / "reference"
