"""The event road's schema (``road.method: event``): its resolved document validates to the
same config (what a run's record holds is read back by ``--resume`` and the API), the base
takes the road's spacing, and the event's own random-road fields are refused."""

import pytest

from ridecli import config
from ridecli.errors import ConfigError

EVENT = {"method": "event", "event": {"shape": "step", "height": -0.08, "length": 0.3}}


def test_resolved_event_road_validates_to_the_same_config():
    loaded, document = config.load("road", {**EVENT, "dx": 0.02, "base": {"class": "D"}})
    assert "class" not in document  # the road's own default class is no part of an event
    assert document["base"]["dx"] == 0.02 and document["base"]["class"] == "D"
    assert document["event"] == {"shape": "step", "height": -0.08, "length": 0.3,
                                 "start": 200.0}
    again, same = config.load("road", document)
    assert again == loaded and same == document
    road = config.to_road(loaded)
    assert (road.shape, road.height, road.length, road.start) == ("step", -0.08, 0.3, 200.0)
    assert not road.deterministic  # a random base: realisations differ


def test_event_fields_belong_to_method_event():
    with pytest.raises(ConfigError, match=r"\[method, event\] event belongs to method "
                                          r"'event', got method 'ou'"):
        config.load("road", {"event": EVENT["event"]})
    with pytest.raises(ConfigError, match=r"\[gq_n0\] method 'event': the random road under "
                                          r"the event goes in base"):
        config.load("road", {**EVENT, "gq_n0": 1e-4})
