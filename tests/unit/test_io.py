"""Atomic output and JSON cleaning."""

import json
import math

import pytest

from ridecli.errors import RideError
from ridecli.output import storage


def test_atomic_write_replaces_whole_file(tmp_path):
    path = tmp_path / "out" / "table.csv"
    storage.atomic_write(path, "a,b\n1,2\n")
    storage.atomic_write(path, "a,b\n3,4\n")
    assert path.read_text() == "a,b\n3,4\n"
    assert [p.name for p in path.parent.iterdir()] == ["table.csv"]  # no temporary left


def test_atomic_write_failure_is_a_ride_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(RideError, match="cannot write"):
        storage.atomic_write(blocker / "inside.csv", "x")


def test_json_has_null_for_nan():
    document = json.loads(storage.json_text({"a": math.nan, "b": [1.0, math.inf], "c": 2}))
    assert document == {"a": None, "b": [1.0, None], "c": 2}


def test_csv_cells():
    text = storage.csv_text([{"x": 0.1, "y": None, "z": "band"}],
                       [("x", "x [m]"), ("y", "y [-]"), ("z", "z")])
    assert text == "x [m],y [-],z\n0.1,,band\n"
