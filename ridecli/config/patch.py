"""Design vectors -> vehicles without a config round trip: the values of a design patched into
the original design's numeric vehicle and assembly (issue 13: rebuilding and re-validating
each design's vehicle document took 15 % of a statlin evaluation, and more than the solve once
the solve was fast).

Only variables that set a link's ``stiffness``, ``damping`` or a parameter of its damper law
are patched, and only designs inside the variables' bounds: :meth:`VehicleBuilder.bounds`
validated both corners of the box, and every field check of those values is an interval
(``stiffness`` in (0, 1e10], ``c2 > 1``, ``eta`` in (0, 1), ...), so every design in the box
passes them too. The laws' own checks run on every patched design (the law is made by the
config's ``to_damper``, as :func:`ridecli.config.to_vehicle` makes it). Any other variable,
or a design outside the box, is built by the :class:`VehicleBuilder` (validated, with its
error messages).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ridecli.config.convert import to_vehicle
from ridecli.errors import ConfigError, ModelError

#: Config groups of links (``seat`` is one link, the others are named maps of links).
LINK_GROUPS = ("seat", "cab_mount", "suspension", "tyre")

#: Numeric damper-law fields a variable may set, by law tag.
LAW_FIELDS = {"linear": ("c",), "power": ("c1", "c2", "c3", "v_bleed"),
              "textbook": ("c", "eta", "n", "v_bleed")}


def _target(path, links):
    """``(link index, field, law field or None)`` a variable path sets, None if not patched.

    ``links``: ``(group, name, LinkConfig)`` in assembly order.
    """
    if not path or path[0] not in LINK_GROUPS:
        return None
    for index, (group, name, link) in enumerate(links):
        key = (group,) if group == "seat" else (group, name)
        if tuple(path[:len(key)]) != key:
            continue
        rest = tuple(path[len(key):])
        if rest in (("stiffness",), ("damping",)):
            return index, rest[0], None
        law = link.damper
        if (len(rest) == 2 and rest[0] == "damper" and law is not None
                and rest[1] in LAW_FIELDS.get(law.law, ())):
            return index, "damper", rest[1]
        return None
    return None


class DesignPatcher:
    """Vehicles and assemblies of design vectors, patched where that is exact.

    Parameters
    ----------
    builder : VehicleBuilder
    lower, upper : sequence of float
        The variables' bounds (designs are patched only when both corners validate).

    Attributes
    ----------
    patchable : bool
        Whether every variable is patched (else every design is built).
    """

    def __init__(self, builder, lower, upper):
        self.builder = builder
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.config = builder.config(builder.original)
        self.vehicle = to_vehicle(self.config)
        self.links = list(self.config.named_links())
        self.targets = [_target(path, self.links) for path in builder.paths]
        self.patchable = all(target is not None for target in self.targets) and self._valid_box()
        self._assemblies = {}

    def _valid_box(self):
        """Whether both corners of the bounds build valid vehicles (what makes every design
        inside valid; ``VehicleBuilder.bounds`` checked them too, with its messages)."""
        try:
            for corner in (self.lower, self.upper):
                self.builder.config(corner)
        except ConfigError:
            return False
        return True

    def _patched(self, design):
        """The vehicle of a design inside the bounds; None where a law refuses it."""
        fields, laws = {}, {}
        for (index, field, law_field), value in zip(self.targets, design, strict=True):
            if field == "damper":
                laws.setdefault(index, {})[law_field] = float(value)
            else:
                fields.setdefault(index, {})[field] = float(value)
        links = list(self.vehicle.links)
        for index in sorted(set(fields) | set(laws)):
            changes = dict(fields.get(index, {}))
            if index in laws:
                law = self.links[index][2].damper.model_copy(update=laws[index])
                try:
                    changes["damper"] = law.to_damper()  # the law's own checks
                except ModelError:
                    return None
            links[index] = replace(links[index], **changes)
        return replace(self.vehicle, links=tuple(links))

    def vehicles(self, designs, damping="nonlinear"):
        """Vehicles and assemblies (with ``damping``) of the designs (n, n_var).

        Returns
        -------
        (list of Vehicle, list of Assembly)
        """
        from ridecli.vehicle import assemble, reassemble

        if damping not in self._assemblies:
            self._assemblies[damping] = assemble(self.vehicle, damping)
        original = self._assemblies[damping]
        vehicles, assemblies = [], []
        for design in np.atleast_2d(designs):
            inside = self.patchable and bool(np.all((design >= self.lower)
                                                    & (design <= self.upper)))
            vehicle = self._patched(design) if inside else None
            if vehicle is None:  # built and validated, with the builder's messages
                vehicle = self.builder(design)
                assemblies.append(assemble(vehicle, damping))
            else:
                assemblies.append(reassemble(original, vehicle, damping))
            vehicles.append(vehicle)
        return vehicles, assemblies
