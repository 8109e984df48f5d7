"""Shared fixtures: the repository's model files (the tests run from a checkout)."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "generated" / "models"


@pytest.fixture(scope="session")
def puma():
    import dh_kinematics as dk

    return dk.Model.from_file(MODELS / "puma560.dh")
