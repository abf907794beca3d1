"""The drop in MuJoCo: an independent multibody model built from the same records.

The rigid unit hangs on MuJoCo's ball joint at the coupling C. Platform and cargo are box
geoms of their masses, so that MuJoCo itself computes G and the inertia about C; the
running-gear sets are point masses at the pivots A and B. Each set stands on a light pad
that slides vertically on a joint spring and damper of the tyre's k and c, and touches
the pivot through a one-sided contact with friction. The ground under B steps down at
t = 0. Nothing here calls the project's kernel or its simulation: from ``rollover_core``
only the records' fields are read (:class:`~rollover_core.unit.TrailerType`,
:class:`~rollover_core.unit.Cargo` and its :class:`~rollover_core.items.CargoItem`,
``TrailerType.platform_mass_kg`` and the measured inertias). A cargo of items is never
taken as its combined box: each item is a geom of its own, welded into the unit, and
MuJoCo composes their mass, centre of gravity and inertia. docs/model.md states each
modelling choice.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Sequence

import mujoco
import mujoco.rollout
import numpy as np

from ..errors import InputError, checked_number
from ..items import CargoItem
from ..unit import Cargo, TrailerType

GRAVITY_M_PER_S2 = 9.81
"""g, as in the thesis [m/s²]."""
FRICTION_COEFFICIENT = 1.0
"""Coulomb friction between pivot and pad: the breakaway level c_brk of eq. 28–31 [-]."""
CONTACT_RADIUS_M = 1.0e-4
"""Radius of the sphere at each pivot [m]; centred one radius above the pivot, so that its
lowest point, where the contact acts, is the pivot itself while the unit is near level."""
CONTACT_IMPEDANCE = 0.9999
"""MuJoCo's constraint impedance (solimp) of the pivot contact: how rigid it is [-]; the
largest MuJoCo takes (it clips higher values to it)."""
PAD_HALF_SIZE_M = 0.2
"""Half the side of a pad's contact face [m]; only its top face is ever touched."""


@dataclass(frozen=True)
class EngineSettings:
    """How MuJoCo integrates the drop (docs/validation.md, convergence study).

    Attributes
    ----------
    timestep_s : float
        MuJoCo's fixed step [s].
    pad_mass_kg : float
        Mass of each pad [kg]. The tyre damper acts on it explicitly, so a step must
        satisfy timestep · c / pad mass ≤ 1 (checked when the model is built).
    contact_impedance : float
        MuJoCo's solimp of the pivot contact, at most 0.9999 [-].
    contact_time_constant_steps : float
        The contact's time constant (solref) in time steps, at least MuJoCo's 2 [-].
    """

    timestep_s: float = 1.0e-4
    pad_mass_kg: float = 20.0
    contact_impedance: float = CONTACT_IMPEDANCE
    contact_time_constant_steps: float = 2.0

    def __post_init__(self):
        checked_number("timestep_s", self.timestep_s, minimum=0.0)
        checked_number("pad_mass_kg", self.pad_mass_kg, minimum=0.0)
        checked_number("contact_impedance", self.contact_impedance, minimum=0.0, maximum=CONTACT_IMPEDANCE)
        checked_number("contact_time_constant_steps", self.contact_time_constant_steps, minimum=2.0,
                       strictly=False)


@dataclass(frozen=True)
class DropCase:
    """One drop: a trailer type, its cargo (one box or several items), the drop height,
    the ground's heel and slope, and the tyres.

    Attributes
    ----------
    trailer : TrailerType
    cargo : Cargo, or a sequence of Cargo and CargoItem
        Each a box of its own on the deck; a Cargo made of items
        (:meth:`Cargo.of_items`) stands for its items, not for their combined box.
    drop_m : float
        How far the ground under B drops at t = 0, d [m].
    heel_rad, slope_rad : float
        Heel β (+: B lower) and slope α (+: C higher) of the ground [rad].
    stiffness_n_per_m, damping_ns_per_m : float or None
        Tyre k [N/m] and c [N·s/m] of one set; the trailer's own when None.
    """

    trailer: TrailerType
    cargo: Cargo | Sequence[Cargo | CargoItem]
    drop_m: float
    heel_rad: float = 0.0
    slope_rad: float = 0.0
    stiffness_n_per_m: float | None = None
    damping_ns_per_m: float | None = None

    def __post_init__(self):
        checked_number("drop_m", self.drop_m, minimum=0.0, strictly=False)
        checked_number("heel_rad", self.heel_rad, minimum=-0.5, maximum=0.5)
        checked_number("slope_rad", self.slope_rad, minimum=-0.5, maximum=0.5)
        if self.stiffness_n_per_m is not None:
            checked_number("stiffness_n_per_m", self.stiffness_n_per_m, minimum=0.0)
        if self.damping_ns_per_m is not None:
            checked_number("damping_ns_per_m", self.damping_ns_per_m, minimum=0.0, strictly=False)

    @property
    def items(self) -> tuple[Box, ...]:
        """The cargo's boxes, one per item."""
        pieces = (self.cargo,) if isinstance(self.cargo, Cargo) else tuple(self.cargo)
        boxes = []
        for index, piece in enumerate(pieces):
            if isinstance(piece, Cargo) and piece.items is not None:
                if not math.isclose(sum(item.mass_kg for item in piece.items), piece.mass_kg, rel_tol=1e-9):
                    raise InputError("cargo", "a cargo of items must weigh what its items weigh")
                boxes.extend(Box.of_item(item) for item in piece.items)
            elif isinstance(piece, Cargo):
                boxes.append(Box.of_cargo(piece))
            elif isinstance(piece, CargoItem):
                boxes.append(Box.of_item(piece))
            else:
                raise InputError(f"cargo[{index}]", "must be a Cargo or a CargoItem")
        return tuple(boxes)

    @property
    def stiffness(self) -> float:
        return self.trailer.tyre_stiffness_n_per_m if self.stiffness_n_per_m is None else self.stiffness_n_per_m

    @property
    def damping(self) -> float:
        return self.trailer.tyre_damping_ns_per_m if self.damping_ns_per_m is None else self.damping_ns_per_m

    @property
    def field(self) -> np.ndarray:
        """The ground's gravity in the unit's frame, g (sin β, −sin α cos β, −cos α cos β) [m/s²]."""
        beta, alpha = self.heel_rad, self.slope_rad
        return GRAVITY_M_PER_S2 * np.array(
            (math.sin(beta), -math.sin(alpha) * math.cos(beta), -math.cos(alpha) * math.cos(beta)))


@dataclass(frozen=True)
class Box:
    """One box of the cargo as MuJoCo gets it: mass [kg], size across, along and up [m],
    its centre of gravity (lateral offset, from the rear end, above the deck) [m] and a
    measured principal inertia about it (Ixx lateral, Iyy longitudinal, Izz vertical)
    [kg·m²], None for MuJoCo to compute the box's."""

    mass_kg: float
    size_m: tuple[float, float, float]
    cg_m: tuple[float, float, float]
    inertia_kgm2: tuple[float, float, float] | None

    @classmethod
    def of_cargo(cls, cargo: Cargo) -> Box:
        return cls(cargo.mass_kg, (cargo.width_m, cargo.length_m, cargo.height_m),
                   (cargo.cg_lateral_offset_m, cargo.cg_from_rear_m, cargo.cg_height_above_deck_m), cargo.inertia_kgm2)

    @classmethod
    def of_item(cls, item: CargoItem) -> Box:
        """An item's box, its centre of gravity where the item declares it (by default half
        its height above its underside, which may be raised above the deck)."""
        own = item.height_m / 2.0 if item.cg_height_above_base_m is None else item.cg_height_above_base_m
        measured = (item.inertia_pitch_kgm2, item.inertia_roll_kgm2, item.inertia_yaw_kgm2)
        inertia = None
        if any(value is not None for value in measured):
            # An axis not measured is the homogeneous box's, m (b² + c²) / 12.
            w, l, h = item.width_m, item.length_m, item.height_m
            box = (item.mass_kg * (l * l + h * h) / 12.0, item.mass_kg * (w * w + h * h) / 12.0,
                   item.mass_kg * (w * w + l * l) / 12.0)
            inertia = tuple(b if m is None else m for b, m in zip(box, measured))
        return cls(item.mass_kg, (item.width_m, item.length_m, item.height_m),
                   (item.centre_lateral_offset_m, item.centre_from_rear_m, item.base_above_deck_m + own), inertia)


@dataclass(frozen=True)
class EngineResult:
    """One MuJoCo run: ϕ(t) about B–C [rad] and its summary.

    ``phi2_deg`` is the largest tilt about B–C [deg] up to a rollover (90 then), ``t_peak_s``
    when it happens [s]; ``normal_force_a_n``/``_b_n`` the static loads the pads were
    preloaded with [N]; ``wall_s`` MuJoCo's own stepping time [s].
    """

    time_s: np.ndarray
    phi_rad: np.ndarray
    phi2_deg: float
    t_peak_s: float
    rollover: bool
    normal_force_a_n: float
    normal_force_b_n: float
    wall_s: float
    steps: int


def _vec(values) -> str:
    return " ".join(f"{float(v):.17g}" for v in values)


def _mass_body(name: str, position, mass: float, size=None, inertia=None) -> str:
    """A body rigidly part of the unit: a box geom of ``size`` (MuJoCo computes its
    inertia) or an explicit principal ``inertia``; no contact."""
    if inertia is not None:
        return (f'<body name="{name}" pos="{_vec(position)}"><inertial pos="0 0 0" mass="{mass:.17g}" '
                f'diaginertia="{_vec(inertia)}"/></body>')
    return (f'<body name="{name}" pos="{_vec(position)}"><geom type="box" size="{_vec(np.asarray(size) / 2.0)}" '
            f'mass="{mass:.17g}" contype="0" conaffinity="0"/></body>')


def model_xml(case: DropCase, settings: EngineSettings) -> str:
    """The MJCF of the case, world frame = the model frame at rest (origin at pivot A, x to
    B, y forward, z up from pivot height)."""
    trailer = case.trailer
    w = trailer.pivot_track_m
    deck_z = trailer.deck_height_m - trailer.pivot_height_m
    coupling = np.array((w / 2.0, trailer.coupling_ahead_of_pivots_m, trailer.coupling_height_above_pivots_m))
    platform_centre = np.array((w / 2.0, trailer.platform_length_m / 2.0 - trailer.pivot_from_rear_m, deck_z / 2.0))
    bodies = [_mass_body("platform", platform_centre - coupling, trailer.platform_mass_kg,
                         size=(trailer.platform_width_m, trailer.platform_length_m, deck_z))]
    for index, box in enumerate(case.items):
        # Each box centred on its declared centre of gravity, as the records define it; a
        # body of its own, welded into the unit (no joint), so MuJoCo composes them all.
        lateral, from_rear, height = box.cg_m
        centre = np.array((w / 2.0 + lateral, from_rear - trailer.pivot_from_rear_m, deck_z + height))
        bodies.append(_mass_body(f"cargo_{index}", centre - coupling, box.mass_kg, size=box.size_m,
                                 inertia=box.inertia_kgm2))
    dt = settings.timestep_s
    # A rigid contact: the shortest time constant MuJoCo allows (two steps), critically
    # damped, at an impedance close to 1.
    impedance = settings.contact_impedance
    contact = (f'condim="3" friction="{FRICTION_COEFFICIENT} 0 0" '
               f'solref="{settings.contact_time_constant_steps * dt:.17g} 1" '
               f'solimp="{impedance:.17g} {impedance:.17g} 0.001 0.5 2"')
    r = CONTACT_RADIUS_M
    gear_mass = trailer.running_gear_set_mass_kg
    # A point mass: MuJoCo needs some inertia, 1 g·m² is nothing beside the unit's.
    point = 'diaginertia="1e-3 1e-3 1e-3"'
    gears = "".join(
        f'<body name="gear_{side}" pos="{_vec(np.array((x, 0.0, 0.0)) - coupling)}">'
        f'<inertial pos="0 0 0" mass="{max(gear_mass, 1e-6):.17g}" {point}/>'
        f'<site name="pivot_{side}" pos="0 0 0"/>'
        f'<geom type="sphere" pos="0 0 {r}" size="{r}" contype="2" conaffinity="0" {contact}/></body>'
        for side, x in (("A", 0.0), ("B", w)))
    k, c = case.stiffness, case.damping
    pads = "".join(
        f'<body name="pad_{side}" pos="{x} 0 0">'
        f'<joint name="tyre_{side}" type="slide" axis="0 0 1" stiffness="{k:.17g}" damping="{c:.17g}"/>'
        # The wheels roll: along the trailer the pad follows the pivot freely.
        f'<joint name="rolling_{side}" type="slide" axis="0 1 0"/>'
        f'<inertial pos="0 0 0" mass="{settings.pad_mass_kg:.17g}" {point}/>'
        f'<geom type="box" size="{PAD_HALF_SIZE_M} {PAD_HALF_SIZE_M} 0.05" pos="0 0 -0.05" contype="0" '
        f'conaffinity="2" {contact}/></body>'
        for side, x in (("A", 0.0), ("B", w)))
    return f"""<mujoco model="rollover drop">
  <compiler inertiafromgeom="auto" angle="radian"/>
  <option timestep="{dt:.17g}" gravity="{_vec(case.field)}" integrator="Euler" cone="elliptic">
    <flag eulerdamp="disable"/>
  </option>
  <worldbody>
    <body name="unit" pos="{_vec(coupling)}">
      <joint name="coupling" type="ball" pos="0 0 0"/>
      <site name="coupling" pos="0 0 0"/>
      {''.join(bodies)}{gears}
    </body>
    {pads}
  </worldbody>
  <sensor>
    <framepos objtype="site" objname="pivot_A"/>
    <framepos objtype="site" objname="pivot_B"/>
    <framepos objtype="site" objname="coupling"/>
    <subtreecom body="unit"/>
  </sensor>
</mujoco>"""


def _ids(model, kind, *names):
    return [mujoco.mj_name2id(model, kind, name) for name in names]


def static_loads(model, data) -> tuple[float, float, float]:
    """N_A, N_B and the lateral load F_x [N] that hold the unit at rest on its pads: the
    three moments about C of MuJoCo's gravity on the unit (the ball joint's bias force at
    rest), balanced by vertical forces at A and B and a lateral force at the pivot line."""
    mujoco.mj_forward(model, data)
    joint, = _ids(model, mujoco.mjtObj.mjOBJ_JOINT, "coupling")
    dof = model.jnt_dofadr[joint]
    gravity_moment = data.qfrc_bias[dof:dof + 3]
    site_a, site_b, site_c = _ids(model, mujoco.mjtObj.mjOBJ_SITE, "pivot_A", "pivot_B", "coupling")
    a, b, c = data.site_xpos[site_a], data.site_xpos[site_b], data.site_xpos[site_c]
    columns = [np.cross(a - c, (0.0, 0.0, 1.0)), np.cross(b - c, (0.0, 0.0, 1.0)), np.cross(b - c, (1.0, 0.0, 0.0))]
    n_a, n_b, f_x = np.linalg.solve(np.column_stack(columns), gravity_moment)
    return float(n_a), float(n_b), float(f_x)


def prepared(case: DropCase, settings: EngineSettings):
    """The model and its data at t = 0: pads preloaded with the static loads, then the
    ground under B stepped down by d. Returns (model, data, N_A, N_B)."""
    if settings.timestep_s * case.damping > settings.pad_mass_kg * (1.0 + 1e-9):
        raise InputError("pad_mass_kg", f"must be at least timestep · c = {settings.timestep_s * case.damping:g} kg "
                                        "for the explicit tyre damper to be stable")
    model = mujoco.MjModel.from_xml_string(model_xml(case, settings))
    data = mujoco.MjData(model)
    n_a, n_b, _ = static_loads(model, data)
    if n_a <= 0.0 or n_b <= 0.0:
        raise InputError("cargo", "both running-gear sets must carry load at rest")
    k = case.stiffness
    pad_weight = -settings.pad_mass_kg * case.field[2]
    tyre_a, tyre_b = _ids(model, mujoco.mjtObj.mjOBJ_JOINT, "tyre_A", "tyre_B")
    qa, qb = model.jnt_qposadr[tyre_a], model.jnt_qposadr[tyre_b]
    # The spring's rest length holds pad and set at zero height: the unit starts at rest.
    model.qpos_spring[qa] = (n_a + pad_weight) / k
    model.qpos_spring[qb] = (n_b + pad_weight) / k - case.drop_m
    # The ground steps down: a pad that the drop leaves hanging starts where its spring
    # lets it rest, as the ground under a wheel is there at once.
    unloaded = model.qpos_spring[qb] - pad_weight / k
    data.qpos[qb] = min(0.0, unloaded)
    mujoco.mj_forward(model, data)
    return model, data, n_a, n_b


def tilt_about_bc(pivot_a, pivot_b, coupling, cg_ga, field) -> np.ndarray:
    """Tilt about B–C (eq. 22–26) of the combined centre of gravity of G and A, against the
    effective up ê = −f/|f|, for arrays of points (n, 3) [rad]; beyond π/2 once it has
    crossed the plane through B–C and ê."""
    up = -np.asarray(field) / np.linalg.norm(field)
    axis = coupling - pivot_b
    along = axis - (axis @ up)[:, None] * up
    along /= np.linalg.norm(along, axis=1)[:, None]
    inward = np.cross(up, along)
    inward *= np.sign(np.einsum("ij,ij->i", pivot_a - pivot_b, inward))[:, None]
    cg = cg_ga - pivot_b
    # From the point of the axis level with the centre of gravity along the axis' heading.
    offset = cg - (np.einsum("ij,ij->i", cg, along) / np.einsum("ij,ij->i", axis, along))[:, None] * axis
    return np.arctan2(offset @ up, np.einsum("ij,ij->i", offset, inward))


def mujoco_drop(case: DropCase, settings: EngineSettings | None = None, run_length_s: float = 1.5) -> EngineResult:
    """Run the drop in MuJoCo for ``run_length_s`` [s] and read ϕ(t) about B–C.

    The tilt is read from the engine's sensors at every step: the positions of the pivot
    sites A and B and of the coupling site C, and the centre of mass of the unit's subtree,
    from which the set at B is taken out (eq. 22–26 use G and A).
    """
    settings = EngineSettings() if settings is None else settings
    checked_number("run_length_s", run_length_s, minimum=0.0)
    model, data, n_a, n_b = prepared(case, settings)
    steps = int(math.ceil(run_length_s / settings.timestep_s))
    state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    initial = np.empty(mujoco.mj_stateSize(model, state_spec))
    mujoco.mj_getState(model, data, initial, state_spec)
    sensors0 = data.sensordata.copy()
    started = time.perf_counter()
    _, sensors = mujoco.rollout.rollout(model, data, initial[None, :], nstep=steps)
    wall = time.perf_counter() - started
    readings = np.vstack((sensors0[None, :], sensors[0]))
    unit_body, gear_b = _ids(model, mujoco.mjtObj.mjOBJ_BODY, "unit", "gear_B")
    total, m_b = model.body_subtreemass[unit_body], model.body_mass[gear_b]
    pivot_a, pivot_b, coupling, cg_all = (readings[:, 3 * i: 3 * i + 3] for i in range(4))
    cg_ga = (total * cg_all - m_b * pivot_b) / (total - m_b)
    phi = tilt_about_bc(pivot_a, pivot_b, coupling, cg_ga, case.field)
    time_s = np.arange(steps + 1) * settings.timestep_s
    over = np.nonzero(phi > 0.5 * math.pi)[0]
    if over.size:
        peak = int(over[0])
        phi2_deg, t_peak = 90.0, float(time_s[peak])
    else:
        peak = int(np.argmax(phi))
        phi2_deg, t_peak = math.degrees(float(phi[peak])), float(time_s[peak])
    return EngineResult(time_s=time_s, phi_rad=phi, phi2_deg=phi2_deg, t_peak_s=t_peak, rollover=bool(over.size),
                        normal_force_a_n=n_a, normal_force_b_n=n_b, wall_s=wall, steps=steps)


def engine_version() -> str:
    """MuJoCo's version string."""
    return mujoco.__version__
