"""The modes result as a library value: its frames, figure and JSON round trip; the naming
from the vehicle's data, not from the truck's body names."""

import ridecli
from ridecli.studies.modes import ModesResult


def test_frames_figure_and_round_trip():
    from matplotlib.figure import Figure

    result = ridecli.modes(vehicle="configs/quarter-car.yaml")
    assert list(result.to_frame()["mode"]) == [1, 2]
    assert len(result.to_frame("damped_modes")) == len(result.damped_modes)
    assert len(result.to_frame("shapes")) == 4  # 2 modes x 2 coordinates
    assert isinstance(result.plot(), Figure)
    again = ModesResult.from_dict(result.to_dict())
    assert again.to_dict() == result.to_dict()


def test_names_follow_the_links_not_the_body_names():
    """Renamed bodies keep their motion words: carried by a tyre -> hop, by a suspension ->
    bounce."""
    document = {
        "bodies": {"hull": {"mass": 2000}, "hub": {"mass": 300}},
        "occupant": {"body": "hull"}, "static_load": {"front": 2000},
        "suspension": {"front": {"upper": {"body": "hull"}, "lower": {"body": "hub"},
                                 "stiffness": 205000, "damping": 6000}},
        "tyre": {"front": {"upper": {"body": "hub"}, "lower": {"body": "road"},
                           "stiffness": 900000, "damping": 0}},
    }
    result = ridecli.modes(vehicle=document)
    assert [row["name"] for row in result.rows] == ["hull bounce", "hub hop"]
    assert [body["level"] for body in result.bodies] == [2, 1]
