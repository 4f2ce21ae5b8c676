"""Paths and config arguments shared by the Python surface."""

from __future__ import annotations

import os
from typing import Any, List, Mapping, Optional, Tuple

from ._paths import DATA_DIR


def data_dir() -> str:
    """Where marblebot's maps/ and config/ are: $MARBLEBOT_DATA, else the source tree (build
    tree) or share/marblebot (installed)."""
    return os.environ.get("MARBLEBOT_DATA") or DATA_DIR


def resolve_data_path(path: Optional[str]) -> str:
    """``path`` if it exists as given (or is absolute), else the same path under data_dir()."""
    if not path:
        return ""
    path = os.fspath(path)
    if os.path.isabs(path) or os.path.exists(path):
        return path
    candidate = os.path.join(data_dir(), path)
    return candidate if os.path.exists(candidate) else path


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _flatten(values: Mapping[str, Any]) -> List[str]:
    out = []
    for key, value in values.items():
        if isinstance(value, Mapping):
            out += [f"{key}.{item}" for item in _flatten(value)]
        else:
            out.append(f"{key}={_text(value)}")
    return out


def overrides_list(overrides: Any) -> List[str]:
    """``["section.key=value", ...]`` from None, a list of such strings, or a mapping
    ``{"section.key": value}`` / ``{"section": {"key": value}}``."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        return [overrides]
    if isinstance(overrides, Mapping):
        return _flatten(overrides)
    return [str(item) for item in overrides]


def config_args(config: Any, overrides: Any, extra: Optional[Mapping[str, Any]] = None
                ) -> Tuple[str, List[str]]:
    """(config file path, overrides) from Env / run's ``config`` (None, a YAML path or a
    mapping) and ``overrides``; ``extra`` (keyword shortcuts) goes last."""
    path = ""
    values: List[str] = []
    if isinstance(config, Mapping):
        values += overrides_list(config)
    elif config is not None:
        path = resolve_data_path(os.fspath(config))
    values += overrides_list(overrides)
    values += overrides_list(dict(extra or {}))
    return path, values
