"""A batch of linear(ised) systems: designs x speeds stacked into arrays for the solvers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.errors import ModelError
from ridecli.vehicle import assemble, static_wheel_loads


@dataclass
class SystemBatch:
    """B systems with the same topology, each driven at its own speed.

    Attributes
    ----------
    mass : ndarray (B, n)
        Diagonal mass matrices [kg] or [kg m^2].
    geometry : ndarray (B, L, n)
        Link deflection per unit coordinate (G).
    road_selection : ndarray (B, L, r)
        Link deflection per unit road elevation (E).
    stiffness : ndarray (B, L)
        Link stiffnesses [N/m].
    damping : ndarray (B, L)
        Linear link damping [N s/m]; zero for nonlinear links.
    nonlinear : tuple of int
        Indices of the links with nonlinear dampers.
    laws : list of list
        ``laws[b][i]``: damper law of nonlinear link ``nonlinear[i]`` in system ``b``.
    speed : ndarray (B,)
        [m/s]
    delays : ndarray (B, r)
        Delay of each road contact behind the leading one [s].
    road_x : ndarray (B, r)
        Road contact positions [m].
    occupant_row : ndarray (B, n)
    suspension : dict
        Name (``front``, ``rear``, ...) -> link index, for the working space.
    tyres : list of (int, str)
        Link index and axle group of each tyre.
    wheel_load : ndarray (B, n_tyres)
        Static load of each tyre [N].
    design : ndarray (B,)
        Index of the design each system belongs to.
    dof_names : tuple of str
        ``body.z`` or ``body.theta`` of each coordinate (for messages).
    link_names : tuple of str
        Name of each link, in assembly order (for messages).
    """

    mass: np.ndarray
    geometry: np.ndarray
    road_selection: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    nonlinear: tuple
    laws: list
    speed: np.ndarray
    delays: np.ndarray
    road_x: np.ndarray
    occupant_row: np.ndarray
    suspension: dict
    tyres: list
    wheel_load: np.ndarray
    design: np.ndarray
    dof_names: tuple = ()
    link_names: tuple = ()

    @property
    def size(self):
        """Number of systems B."""
        return self.mass.shape[0]

    def subset(self, indices):
        """The systems ``indices`` of this batch, as a batch of their own."""
        indices = np.asarray(indices)
        fields = {}
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray):
                fields[name] = value[indices]
            elif name == "laws":
                fields[name] = [value[i] for i in indices]
            else:
                fields[name] = value
        return SystemBatch(**fields)

    def stiffness_matrix(self):
        """``K = G^T diag(k) G`` stacked over the batch, (B, n, n) [N/m]."""
        g = self.geometry
        return np.swapaxes(g, 1, 2) @ (self.stiffness[:, :, None] * g)

    def damping_matrix(self, damping=None):
        """``C = G^T diag(c) G`` stacked over the batch, (B, n, n) [N s/m], with the link
        damping ``damping`` (B, L) replacing :attr:`damping` when given [N s/m]."""
        c = self.damping if damping is None else damping
        g = self.geometry
        return np.swapaxes(g, 1, 2) @ (c[:, :, None] * g)

    def road_matrices(self, damping=None):
        """``K_r = G^T diag(k) E`` and ``C_r = G^T diag(c) E`` stacked over the batch,
        (B, n, r) each [N/m], [N s/m]; ``damping`` as :meth:`damping_matrix`'s."""
        c = self.damping if damping is None else damping
        gt, e = np.swapaxes(self.geometry, 1, 2), self.road_selection
        return gt @ (self.stiffness[:, :, None] * e), gt @ (c[:, :, None] * e)

    def matrices(self, damping=None):
        """Return ``K, C, K_r, C_r`` stacked over the batch.

        Parameters
        ----------
        damping : ndarray (B, L), optional
            Link damping replacing :attr:`damping` (statistical linearisation) [N s/m].
        """
        return (self.stiffness_matrix(), self.damping_matrix(damping),
                *self.road_matrices(damping))


def build_batch(vehicles, speeds, damping="nonlinear", assemblies=None):
    """Stack every vehicle at every speed into one :class:`SystemBatch`.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        Designs with the same bodies and links (values may differ).
    speeds : sequence of float
        [m/s]
    damping : {"nonlinear", "equivalent"}
    assemblies : sequence of Assembly, optional
        The vehicles' assemblies with ``damping``, when already made
        (:func:`ridecli.vehicle.reassemble`).

    Returns
    -------
    SystemBatch
        System ``b = design * len(speeds) + speed_index``.
    """
    speeds = np.asarray(speeds, dtype=float)
    if speeds.size == 0 or np.any(speeds <= 0):
        raise ModelError("speeds must be positive")
    if assemblies is None:
        assemblies = [assemble(vehicle, damping) for vehicle in vehicles]
    first = assemblies[0]
    for other in assemblies[1:]:
        if other.geometry.shape != first.geometry.shape or other.nonlinear != first.nonlinear:
            raise ModelError("all designs of a batch must share bodies and links")
    reference = vehicles[0]
    suspension = {
        link.name.split(".", 1)[-1]: index
        for index, link in enumerate(reference.links)
        if link.role == "suspension"
    }
    tyres = [(index, link.axle) for index, link in enumerate(reference.links)
             if link.role == "tyre"]
    n_speeds = speeds.size
    repeat = np.repeat

    def stack(name):  # (np.array stacks arrays of one shape as np.stack, without its wrapper)
        values = np.array([getattr(a, name) for a in assemblies])
        return values if n_speeds == 1 else repeat(values, n_speeds, axis=0)

    laws = []
    for vehicle, assembly in zip(vehicles, assemblies, strict=True):
        design_laws = [vehicle.links[j].damper for j in assembly.nonlinear]
        laws.extend([design_laws] * n_speeds)
    wheel_load = repeat(np.array([static_wheel_loads(v) for v in vehicles]), n_speeds, axis=0)
    speed = np.tile(speeds, len(vehicles))
    road_x = stack("road_x")
    return SystemBatch(
        mass=stack("mass"),
        geometry=stack("geometry"),
        road_selection=stack("road_selection"),
        stiffness=stack("stiffness"),
        damping=stack("damping"),
        nonlinear=first.nonlinear,
        laws=laws,
        speed=speed,
        delays=(road_x[:, :1] - road_x) / speed[:, None],
        road_x=road_x,
        occupant_row=stack("occupant_row"),
        suspension=suspension,
        tyres=tyres,
        wheel_load=wheel_load,
        design=repeat(np.arange(len(vehicles)), n_speeds),
        dof_names=first.dof_names,
        link_names=tuple(link.name for link in reference.links),
    )
