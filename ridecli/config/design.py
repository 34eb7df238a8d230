"""Design vectors -> vehicles: the values of a design set at their vehicle config paths and
validated like any vehicle file."""

from __future__ import annotations

import copy

from ridecli.config.convert import to_vehicle
from ridecli.config.loading import validate
from ridecli.config.optimise import VARIABLE_UNITS
from ridecli.errors import ConfigError


def _missing(document, path):
    """`` (the vehicle has no a.b; its a: x, y)`` for a path the document lacks, else ''."""
    node = document
    for depth, key in enumerate(path):
        if not isinstance(node, dict):
            return ""
        if key not in node:
            where = ".".join(path[:depth])
            return (f" (the vehicle has no {'.'.join(path[:depth + 1])}; its "
                    f"{where or 'config'} has: {', '.join(map(str, node)) or 'nothing'})")
        node = node[key]
    return ""


class VehicleBuilder:
    """Vehicles from design values at config paths: the bridge from a design vector to the
    model, validated like any vehicle file (picklable, for worker processes).

    Parameters
    ----------
    document : dict
        A resolved vehicle document.
    variables : dict
        Name -> :class:`VariableConfig`.
    source : str
        How errors name the variables, e.g. the optimise config's file.
    """

    def __init__(self, document, variables, source="optimise config"):
        self.document = copy.deepcopy(document)
        self.names = list(variables)
        self.paths = [tuple(v.path.split(".")) for v in variables.values()]
        self.original = []
        for name, path in zip(self.names, self.paths, strict=True):
            node = self.document
            for key in path:
                node = node.get(key) if isinstance(node, dict) else None
            if isinstance(node, bool) or not isinstance(node, int | float):
                raise ConfigError(f"{source}: [variables -> {name} -> path] "
                                  f"{'.'.join(path)} is not a number in the vehicle config"
                                  f"{_missing(self.document, path)}")
            self.original.append(float(node))

    def units(self, variables):
        """Unit of each variable: given, or inferred from its path and the vehicle config."""
        found = []
        for variable, path in zip(variables.values(), self.paths, strict=True):
            if variable.unit is not None:
                found.append(variable.unit)
            elif path[-1] == "c1":
                node = self.document
                for key in path[:-1]:
                    node = node[key]
                found.append(f"N/({node.get('velocity_unit', 'mm/s')})^c3")
            else:
                found.append(VARIABLE_UNITS[path[-1]])
        return found

    def bounds(self, variables, source, section):
        """The variables' lower and upper bounds [their units], once the original design is
        found inside them and both corners of the box build valid vehicles.

        Parameters
        ----------
        variables : dict
            Name -> :class:`VariableConfig`, those the builder was made with.
        source : callable
            ``source(*path)``: how an error names the field (the file or the override).
        section : str
            The config holding the variables (``optimise``, ``pareto``), for the corners' errors.

        Returns
        -------
        (list of float, list of float)
        """
        lower = [variable.lower for variable in variables.values()]
        upper = [variable.upper for variable in variables.values()]
        for name, value, low, high in zip(variables, self.original, lower, upper, strict=True):
            if not low <= value <= high:
                raise ConfigError(f"{source('variables', name)}: [variables -> {name}] the "
                                  f"original value {value:g} lies outside the bounds "
                                  f"[{low:g}, {high:g}]")
        for values in (lower, upper):
            self.config(values, source=f"{section} config: a corner of the bounds")
        return lower, upper

    def document_of(self, values):
        """The vehicle document with the design's values set."""
        document = copy.deepcopy(self.document)
        for path, value in zip(self.paths, values, strict=True):
            node = document
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = float(value)
        return document

    def config(self, values, source="design"):
        """Validated vehicle config of a design."""
        return validate("vehicle", self.document_of(values), source)

    def __call__(self, values):
        """Numeric vehicle of a design."""
        return to_vehicle(self.config(values))

    def patcher(self, lower, upper):
        """:class:`~ridecli.config.patch.DesignPatcher` of this builder's designs within the
        bounds ``lower``, ``upper`` (those :meth:`bounds` validated)."""
        from ridecli.config.patch import DesignPatcher

        return DesignPatcher(self, lower, upper)

