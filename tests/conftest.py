"""Shared fixtures: the shipped configs as numeric vehicles and the paper's road."""

import subprocess
import sys
from pathlib import Path

import pytest

from ridecli import config
from ridecli.road import OrnsteinUhlenbeckRoad, RoadSpectrum

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"

#: Shorter runs for command-line tests: 8 s with a 2 s transient keep the suite fast.
SHORT = ["--set", "run.duration=8", "--set", "run.transient=2"]


def ride(*arguments, cwd=None):
    """Run ``python -m ridecli`` with arguments; the completed process."""
    return subprocess.run([sys.executable, "-m", "ridecli", *arguments], capture_output=True,
                          text=True, cwd=cwd or ROOT, timeout=300)


def load_vehicle(name):
    """Numeric vehicle of ``configs/<name>.yaml``."""
    vehicle_config, _ = config.load("vehicle", CONFIGS / f"{name}.yaml")
    return config.to_vehicle(vehicle_config)


@pytest.fixture(scope="session")
def truck():
    return load_vehicle("vehicle")


@pytest.fixture(scope="session")
def tandem():
    return load_vehicle("tandem")


@pytest.fixture(scope="session")
def quarter_car():
    return load_vehicle("quarter-car")


@pytest.fixture(scope="session")
def class_c_road():
    return OrnsteinUhlenbeckRoad(RoadSpectrum(256e-6))
