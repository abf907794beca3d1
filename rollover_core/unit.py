"""From a trailer type and a cargo to one rigid unit in the model frame.

The platform is a homogeneous slab (tare minus the two running-gear sets) covering the
deck, from pivot height up to the deck surface. The cargo is a homogeneous box centred
horizontally on its centre of gravity and standing on the deck, unless a measured inertia
is given. Platform and cargo combine into G by the parallel-axis theorem. The model frame
has its origin at pivot A (left), x to the right, y forward, z up from pivot height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError, checked_number
from .items import CargoItem, combine_items
from .rigid_unit import RigidUnit, box_principal_inertia


@dataclass(frozen=True)
class TrailerType:
    """A rolltrailer type: the figures the model needs.

    Attributes
    ----------
    name : str
        Type designation.
    pivot_track_m : float
        Lateral distance between the running-gear pivots A and B, w [m].
    pivot_height_m : float
        Pivot (rocker-arm oscillation axis) height above ground [m].
    pivot_from_rear_m : float
        Distance of the pivot line from the trailer's rear end [m].
    coupling_ahead_of_pivots_m : float
        Gooseneck coupling C ahead of the pivot line, rC_y [m].
    coupling_height_above_pivots_m : float
        Height of C relative to the pivots, rC_z [m].
    deck_height_m : float
        Deck surface height above ground [m].
    platform_length_m, platform_width_m : float
        Deck length and width [m].
    tare_mass_kg : float
        Empty trailer mass including the running gear [kg].
    running_gear_set_mass_kg : float
        Mass of each of the two running-gear sets, m_A = m_B [kg].
    swl_kg : float
        Safe working load [kg].
    axle_oscillation_limit_deg : float
        Largest oscillation of the running gear about its pivot [°].
    tyre_stiffness_n_per_m : float
        Vertical tyre stiffness of one running-gear set, k [N/m].
    tyre_damping_ns_per_m : float
        Tyre damping of one running-gear set, c [N·s/m].
    side_overhang_limit_m : float
        How far cargo may stand out beyond each side of the deck [m].
    rear_overhang_limit_m, front_overhang_limit_m : float
        How far cargo may stand out beyond the rear and the front end of the deck [m].
    running_gear_set_capacity_kg : float or None
        Static load one running-gear set may carry, as a ground load including the set's
        own mass (N_A/g, N_B/g) [kg]; None when not stated (not checked).
    coupling_capacity_kg : float or None
        Static vertical load the gooseneck coupling may carry (N_C/g) [kg]; None when not
        stated.
    """

    name: str
    pivot_track_m: float
    pivot_height_m: float
    pivot_from_rear_m: float
    coupling_ahead_of_pivots_m: float
    coupling_height_above_pivots_m: float
    deck_height_m: float
    platform_length_m: float
    platform_width_m: float
    tare_mass_kg: float
    running_gear_set_mass_kg: float
    swl_kg: float
    axle_oscillation_limit_deg: float
    tyre_stiffness_n_per_m: float = 1.0e7
    tyre_damping_ns_per_m: float = 1.5e5
    side_overhang_limit_m: float = 0.0
    rear_overhang_limit_m: float = 0.0
    front_overhang_limit_m: float = 0.0
    running_gear_set_capacity_kg: float | None = None
    coupling_capacity_kg: float | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError("name", "must be a non-empty text")
        for field_name in (
            "pivot_track_m",
            "pivot_height_m",
            "pivot_from_rear_m",
            "coupling_ahead_of_pivots_m",
            "deck_height_m",
            "platform_length_m",
            "platform_width_m",
            "tare_mass_kg",
            "swl_kg",
            "tyre_stiffness_n_per_m",
        ):
            checked_number(field_name, getattr(self, field_name), minimum=0.0)
        checked_number("coupling_height_above_pivots_m", self.coupling_height_above_pivots_m)
        checked_number("running_gear_set_mass_kg", self.running_gear_set_mass_kg, minimum=0.0, strictly=False)
        checked_number("tyre_damping_ns_per_m", self.tyre_damping_ns_per_m, minimum=0.0, strictly=False)
        checked_number("axle_oscillation_limit_deg", self.axle_oscillation_limit_deg, minimum=0.0, maximum=90.0)
        for field_name in ("side_overhang_limit_m", "rear_overhang_limit_m", "front_overhang_limit_m"):
            checked_number(field_name, getattr(self, field_name), minimum=0.0, strictly=False)
        for field_name in ("running_gear_set_capacity_kg", "coupling_capacity_kg"):
            if getattr(self, field_name) is not None:
                checked_number(field_name, getattr(self, field_name), minimum=0.0)
        if self.deck_height_m <= self.pivot_height_m:
            raise InputError("deck_height_m", "must be above the pivot height")
        if self.pivot_track_m > self.platform_width_m:
            raise InputError("pivot_track_m", "must not exceed the platform width")
        if self.pivot_from_rear_m >= self.platform_length_m:
            raise InputError("pivot_from_rear_m", "must lie within the platform length")
        if 2.0 * self.running_gear_set_mass_kg > self.tare_mass_kg:
            raise InputError("running_gear_set_mass_kg", "two sets must not weigh more than the tare mass")

    @property
    def platform_mass_kg(self) -> float:
        """Tare minus the two running-gear sets: the slab part of G [kg]."""
        return self.tare_mass_kg - 2.0 * self.running_gear_set_mass_kg


@dataclass(frozen=True)
class Cargo:
    """A high-and-heavy cargo item.

    Attributes
    ----------
    mass_kg : float
        Cargo mass [kg].
    length_m, width_m, height_m : float
        Outer dimensions: along the trailer, across it, and up [m].
    cg_lateral_offset_m : float
        Centre of gravity's offset from the trailer centreline, positive to the right
        (towards pivot B) [m].
    cg_from_rear_m : float
        Centre of gravity's distance from the trailer's rear end [m].
    cg_height_above_deck_m : float
        Centre of gravity's height above the deck surface [m].
    inertia_kgm2 : (float, float, float) or None
        Measured principal inertia (Ixx lateral, Iyy longitudinal, Izz vertical axis)
        about the cargo's centre of gravity [kg·m²]; None for a homogeneous box.
    items : tuple of CargoItem or None
        The pieces the cargo is made of (:mod:`rollover_core.items`); None for one box. Build
        such a cargo with :meth:`Cargo.of_items`: its mass and centre of gravity are then the
        items' combined ones, its length, width and height those of the box enclosing them
        (the height up to the highest top above the deck), and overhang and ground contact
        are those of each item's own box.
    """

    mass_kg: float
    length_m: float
    width_m: float
    height_m: float
    cg_lateral_offset_m: float
    cg_from_rear_m: float
    cg_height_above_deck_m: float
    inertia_kgm2: tuple[float, float, float] | None = None
    items: tuple[CargoItem, ...] | None = None

    def __post_init__(self):
        if self.items is not None:
            items = tuple(self.items)
            if not items:
                raise InputError("items", "must hold at least one item")
            for index, item in enumerate(items):
                if not isinstance(item, CargoItem):
                    raise InputError(f"items[{index}]", "must be a cargo item")
            if self.inertia_kgm2 is not None:
                raise InputError("inertia_kgm2", "give the measured inertia by item, not for the whole cargo")
            object.__setattr__(self, "items", items)
        for field_name in ("mass_kg", "length_m", "width_m", "height_m", "cg_from_rear_m", "cg_height_above_deck_m"):
            checked_number(field_name, getattr(self, field_name), minimum=0.0)
        checked_number("cg_lateral_offset_m", self.cg_lateral_offset_m)
        if self.inertia_kgm2 is not None:
            inertia = tuple(self.inertia_kgm2)
            if len(inertia) != 3:
                raise InputError("inertia_kgm2", "must give three values (Ixx, Iyy, Izz)")
            for axis, value in zip(("Ixx", "Iyy", "Izz"), inertia):
                checked_number(f"inertia_kgm2.{axis}", value, minimum=0.0)
            object.__setattr__(self, "inertia_kgm2", tuple(float(v) for v in inertia))
        problems = cargo_consistency_problems(self.height_m, self.cg_height_above_deck_m, self.inertia_kgm2)
        if problems:
            raise problems[0]

    @classmethod
    def of_items(cls, items) -> "Cargo":
        """The cargo of several items, with their combined mass and centre of gravity
        (:func:`rollover_core.items.combine_items`)."""
        combined = combine_items(items)
        return cls(mass_kg=combined.mass_kg, length_m=combined.length_m, width_m=combined.width_m,
                   height_m=combined.height_m, cg_lateral_offset_m=combined.cg_lateral_offset_m,
                   cg_from_rear_m=combined.cg_from_rear_m, cg_height_above_deck_m=combined.cg_height_above_deck_m,
                   items=tuple(items))

    def principal_inertia(self) -> tuple[float, float, float]:
        """Inertia about the cargo's centre of gravity (Ixx, Iyy, Izz), model axes [kg·m²]:
        the measured one, or a homogeneous box's; of items, the diagonal of
        :meth:`inertia_tensor`."""
        if self.items is not None:
            tensor = self.inertia_tensor()
            return (tensor[0][0], tensor[1][1], tensor[2][2])
        if self.inertia_kgm2 is not None:
            return self.inertia_kgm2
        return box_principal_inertia(self.mass_kg, self.width_m, self.length_m, self.height_m)

    def inertia_tensor(self) -> tuple:
        """Inertia tensor about the cargo's centre of gravity, model axes [kg·m²]: the
        principal one as a diagonal, or the items' combined (scaled with the mass when a
        tolerance varies it)."""
        if self.items is None:
            principal = self.principal_inertia()
            return tuple(tuple(principal[i] if i == j else 0.0 for j in range(3)) for i in range(3))
        combined = combine_items(self.items)
        scale = self.mass_kg / combined.mass_kg
        return combined.inertia_kgm2 if scale == 1.0 else tuple(tuple(v * scale for v in row)
                                                                for row in combined.inertia_kgm2)

    def footprints(self) -> tuple["Footprint", ...]:
        """The boxes that stand on the deck: the cargo's one, centred on its CG and standing on
        the deck, or each item's."""
        if self.items is None:
            return (Footprint(self.cg_lateral_offset_m, self.cg_from_rear_m, 0.0, self.length_m, self.width_m,
                              self.height_m, None),)
        return tuple(Footprint(item.centre_lateral_offset_m, item.centre_from_rear_m, item.base_above_deck_m,
                               item.length_m, item.width_m, item.height_m, index)
                     for index, item in enumerate(self.items))


@dataclass(frozen=True)
class Footprint:
    """One box of the cargo on the deck: centre of its footprint (lateral offset, from the
    rear end), its underside above the deck, length, width, height [m]; ``item`` its index
    among the cargo's items (None for a one-box cargo)."""

    lateral_centre_m: float
    centre_from_rear_m: float
    base_above_deck_m: float
    length_m: float
    width_m: float
    height_m: float
    item: int | None

    def field(self, name: str, single: str) -> str:
        """The input field to name: the item's ``name`` or the one-box cargo's ``single``."""
        return single if self.item is None else f"items[{self.item}].{name}"


def cargo_consistency_problems(height_m, cg_height_above_deck_m, inertia_kgm2=None) -> list[InputError]:
    """The rules that tie a cargo's figures together, each checked where its figures are
    numbers (so that a caller can report them beside other problems with the same input):
    the centre of gravity inside the cargo, and an inertia some rigid body has.

    Parameters
    ----------
    height_m, cg_height_above_deck_m : float or anything
        Cargo height and CG height above the deck [m]; not a finite number: not checked.
    inertia_kgm2 : (Ixx, Iyy, Izz) or None
        Measured principal inertia [kg·m²].
    """
    def number(value):
        return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)

    problems = []
    if number(height_m) and number(cg_height_above_deck_m) and cg_height_above_deck_m > height_m:
        problems.append(InputError("cg_height_above_deck_m",
                                   "the centre of gravity must lie inside the cargo, not above its top"))
    try:
        inertia = tuple(inertia_kgm2) if inertia_kgm2 is not None else ()
    except TypeError:
        inertia = ()
    if len(inertia) == 3 and all(number(v) for v in inertia):
        i_xx, i_yy, i_zz = inertia
        if i_xx + i_yy < i_zz or i_yy + i_zz < i_xx or i_zz + i_xx < i_yy:
            problems.append(InputError(
                "inertia_kgm2", "no rigid body has these inertias (each must not exceed the sum of the others)"))
    return problems


@dataclass(frozen=True)
class Overhang:
    """How far the cargo box stands out beyond each edge of the deck; 0 where it does not [m]."""

    left_m: float
    right_m: float
    rear_m: float
    front_m: float

    @property
    def any(self) -> bool:
        return max(self.left_m, self.right_m, self.rear_m, self.front_m) > 0.0


def _footprint_overhang(trailer: TrailerType, box: "Footprint") -> Overhang:
    half_deck = trailer.platform_width_m / 2.0
    half_width = box.width_m / 2.0
    rear_end = box.centre_from_rear_m - box.length_m / 2.0
    front_end = box.centre_from_rear_m + box.length_m / 2.0
    return Overhang(
        left_m=max(0.0, half_width - box.lateral_centre_m - half_deck),
        right_m=max(0.0, half_width + box.lateral_centre_m - half_deck),
        rear_m=max(0.0, -rear_end),
        front_m=max(0.0, front_end - trailer.platform_length_m),
    )


def cargo_overhang(trailer: TrailerType, cargo: Cargo) -> Overhang:
    """The cargo's overhang beyond the deck as placed (box centred on its CG; of items, the
    furthest any item stands out at each edge) [m]."""
    each = [_footprint_overhang(trailer, box) for box in cargo.footprints()]
    return Overhang(*(max(getattr(o, edge) for o in each) for edge in ("left_m", "right_m", "rear_m", "front_m")))


def check_cargo_fits(trailer: TrailerType, cargo: Cargo) -> Overhang:
    """The cargo's overhang, or :class:`InputError` unless the cargo stands on the deck within
    the trailer's overhang limits with its centre of gravity over the deck.

    The field named is the one to change: ``width_m`` or ``length_m`` when the cargo could not
    stand within the limits even centred, else the CG position that pushes it past one. Of
    items, each item is checked with its own box and centre, and the field is the item's
    (``items[1].centre_lateral_offset_m``).
    """
    side, rear, front = trailer.side_overhang_limit_m, trailer.rear_overhang_limit_m, trailer.front_overhang_limit_m
    widest = trailer.platform_width_m + 2.0 * side
    longest = trailer.platform_length_m + rear + front
    what = "the cargo" if cargo.items is None else None
    for box in cargo.footprints():
        name = what or f"item {box.item + 1}"
        if box.width_m > widest + 1e-12:
            raise InputError(box.field("width_m", "width_m"),
                             f"{name} is {box.width_m:g} m wide, wider than the deck "
                             f"({trailer.platform_width_m:g} m) with its side overhang limit of {side:g} m "
                             f"allows ({widest:g} m)")
        if box.length_m > longest + 1e-12:
            raise InputError(box.field("length_m", "length_m"),
                             f"{name} is {box.length_m:g} m long, longer than the deck "
                             f"({trailer.platform_length_m:g} m) with its end overhang limits of {rear:g} m "
                             f"rear and {front:g} m front allows ({longest:g} m)")
        lateral = box.field("centre_lateral_offset_m", "cg_lateral_offset_m")
        along = box.field("centre_from_rear_m", "cg_from_rear_m")
        centre = "the centre of gravity" if box.item is None else "the item's centre"
        if abs(box.lateral_centre_m) > trailer.platform_width_m / 2.0:
            raise InputError(lateral, f"{centre} must lie over the deck")
        if not 0.0 <= box.centre_from_rear_m <= trailer.platform_length_m:
            raise InputError(along, f"{centre} must lie over the deck")
        overhang = _footprint_overhang(trailer, box)
        for value, limit, where in ((overhang.rear_m, rear, "rear end"), (overhang.front_m, front, "front end")):
            if value > limit + 1e-12:
                raise InputError(along, f"{name} would overhang the {where} of the deck by {value:.2f} m; "
                                        f"the trailer allows at most {limit:g} m")
        for value, where in ((overhang.left_m, "left"), (overhang.right_m, "right")):
            if value > side + 1e-12:
                raise InputError(lateral, f"{name} would overhang the {where} side of the deck by "
                                          f"{value:.2f} m; the trailer allows at most {side:g} m")
    if cargo.items is not None:
        if abs(cargo.cg_lateral_offset_m) > trailer.platform_width_m / 2.0 or not (
                0.0 <= cargo.cg_from_rear_m <= trailer.platform_length_m):
            raise InputError("items", "the items' combined centre of gravity must lie over the deck")
    return cargo_overhang(trailer, cargo)


def _shifted_inertia(tensor: tuple, mass: float, offset: tuple) -> list:
    """Parallel-axis theorem: the inertia (given as its tensor about the body's own CG)
    about a point ``offset`` away, I + m (|o|² 1 − o oᵀ) [kg·m²]."""
    squared = offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]
    return [
        [(tensor[i][j] + mass * squared if i == j else tensor[i][j]) - mass * offset[i] * offset[j] for j in range(3)]
        for i in range(3)
    ]


def _diagonal(principal: tuple) -> tuple:
    return tuple(tuple(principal[i] if i == j else 0.0 for j in range(3)) for i in range(3))


def _assembly(trailer: TrailerType, cargo_mass, cargo_cg, cargo_tensor):
    """Platform and cargo combined: mass [kg], centre of gravity [m] and inertia about it
    [kg·m²] in the model frame. The cargo's figures may be floats, or arrays of one shape
    for many cargoes at once (the sums are the same)."""
    centre_x = trailer.pivot_track_m / 2.0
    deck_z = trailer.deck_height_m - trailer.pivot_height_m
    platform_mass = trailer.platform_mass_kg
    platform_cg = (centre_x, trailer.platform_length_m / 2.0 - trailer.pivot_from_rear_m, deck_z / 2.0)
    platform_inertia = box_principal_inertia(platform_mass, trailer.platform_width_m, trailer.platform_length_m, deck_z)
    mass = platform_mass + cargo_mass
    cg = tuple((platform_mass * p + cargo_mass * q) / mass for p, q in zip(platform_cg, cargo_cg))
    about_platform = _shifted_inertia(_diagonal(platform_inertia), platform_mass, tuple(p - g for p, g in zip(platform_cg, cg)))
    about_cargo = _shifted_inertia(cargo_tensor, cargo_mass, tuple(q - g for q, g in zip(cargo_cg, cg)))
    return mass, cg, tuple(tuple(p + q for p, q in zip(*rows)) for rows in zip(about_platform, about_cargo))


def _cargo_cg(trailer: TrailerType, lateral_offset, from_rear, height_above_deck):
    """The cargo's centre of gravity in the model frame [m]."""
    return (trailer.pivot_track_m / 2.0 + lateral_offset, from_rear - trailer.pivot_from_rear_m,
            trailer.deck_height_m - trailer.pivot_height_m + height_above_deck)


def assemble_unit(trailer: TrailerType, cargo: Cargo) -> RigidUnit:
    """Combine platform and cargo into the rigid unit G in the model frame.

    Returns
    -------
    RigidUnit
        m_G = platform + cargo mass [kg], r_G their combined centre of gravity [m], I_G the
        combined inertia about r_G [kg·m²], m_A = m_B the running-gear sets [kg],
        r_C = (w/2, rC_y, rC_z) [m].

    Raises
    ------
    InputError
        If the cargo does not stand on the deck (see :func:`check_cargo_fits`).
    """
    check_cargo_fits(trailer, cargo)
    # Plain floats, not numpy: for one unit of 3-vectors numpy costs more than the sums.
    mass, cg, inertia = _assembly(trailer, cargo.mass_kg, _cargo_cg(trailer, cargo.cg_lateral_offset_m,
                                                                     cargo.cg_from_rear_m, cargo.cg_height_above_deck_m),
                                  cargo.inertia_tensor())
    return RigidUnit(
        pivot_track_m=trailer.pivot_track_m,
        r_C_m=(trailer.pivot_track_m / 2.0, trailer.coupling_ahead_of_pivots_m, trailer.coupling_height_above_pivots_m),
        r_G_m=cg,
        mass_G_kg=mass,
        mass_A_kg=trailer.running_gear_set_mass_kg,
        mass_B_kg=trailer.running_gear_set_mass_kg,
        inertia_G_kgm2=inertia,
    )


def varied_unit_arrays(trailer: TrailerType, cargo: Cargo, offsets) -> dict:
    """Keyword arguments of :func:`rollover_core.bump.bump_arrays` for K variants of one cargo,
    both sides as one batch of shape (2, K): index 0 the bump under A (the mirrored units),
    1 under B.

    ``offsets`` (4, K): deviations of the CG height, lateral offset and position along the
    trailer from the declared ones [m], and of the cargo mass as a fraction of it [-] (the
    inertia scales with the mass; the box keeps its size and place on the deck, which is
    checked for the declared cargo only). Vectors and the inertia come as tuples of their
    components, and what is the same on both sides is given once: as floats what no offset
    changes (B, C and the running-gear masses; C lies on the centreline, so the mirror
    keeps it), as arrays (K,) G's y and z and most of the inertia; the bump computes each
    once. Without ``d``.
    """
    dh, dl, da, dm = (np.asarray(v, dtype=float) for v in offsets)
    scale = 1.0 + dm
    # Zeros stay floats: a product of inertia of a box is none, however the mass varies.
    tensor = tuple(tuple(value * scale if value else 0.0 for value in row) for row in cargo.inertia_tensor())
    mass, cg, inertia = _assembly(trailer, cargo.mass_kg * scale,
                                  _cargo_cg(trailer, cargo.cg_lateral_offset_m + dl, cargo.cg_from_rear_m + da,
                                            cargo.cg_height_above_deck_m + dh), tensor)
    w = trailer.pivot_track_m
    count = dh.shape
    gx = np.broadcast_to(cg[0], count)
    # Reflecting x about the centreline negates the products of inertia with x once; the
    # rest of the tensor, like G's y and z, is the same on both sides.
    tensor = tuple(tuple(np.array((-value, value)) if (i == 0) != (j == 0) else value for j, value in enumerate(row))
                   for i, row in enumerate(inertia))
    return {
        "r_B": (w, 0.0, 0.0),
        "r_C": (w / 2.0, trailer.coupling_ahead_of_pivots_m, trailer.coupling_height_above_pivots_m),
        "r_G": (np.array((w - gx, gx)), cg[1], cg[2]),
        "m_G": mass,
        "m_A": trailer.running_gear_set_mass_kg,
        "m_B": trailer.running_gear_set_mass_kg,
        "inertia_G": tensor,
    }
