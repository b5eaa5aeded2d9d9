"""Shared fixtures: the repository root and the smoke configuration of the pipeline."""

from __future__ import annotations

import copy
import os
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]

# As the Makefile: no on-screen GL (the render stage asks for EGL itself), one BLAS thread.
os.environ.setdefault("MUJOCO_GL", "disable")
os.environ.setdefault("OMP_NUM_THREADS", "1")


def repo_params():
    """The repository's params.yaml, validated: every test's source of config values (the schema
    holds none)."""
    from selfconf.config import load_params

    return load_params(ROOT / "params.yaml")


def with_(model, **changes):
    """``model`` with ``changes`` applied and validated again (a test's explicit variant)."""
    return type(model).model_validate({**model.model_dump(), **changes})


def merge(base: dict, overrides: dict) -> dict:
    """Recursively replace ``base``'s keys by ``overrides``' (a new dict; inputs untouched)."""
    out = copy.deepcopy(base)
    for key, val in overrides.items():
        if isinstance(val, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], val)
        else:
            out[key] = copy.deepcopy(val)
    return out


def smoke_params_dict() -> dict:
    """params.yaml with tests/smoke_overrides.yaml applied."""
    base = yaml.safe_load((ROOT / "params.yaml").read_text())
    return merge(base, yaml.safe_load((ROOT / "tests" / "smoke_overrides.yaml").read_text()))


@pytest.fixture
def smoke_params() -> dict:
    return smoke_params_dict()
