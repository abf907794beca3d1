"""Where MuJoCo and the simulation part on the soft tyres: a diagnostic MuJoCo model.

:func:`rigid_unit_with_tyre_law` keeps MuJoCo's rigid unit of :mod:`.engine` (the ball
joint at C, the box geoms whose mass MuJoCo composes, the point masses at A and B, the
field, the reading of ϕ) and takes away the pads and MuJoCo's contact: the tyre forces of
eq. 27–31 are applied at the pivots instead, computed here from MuJoCo's state at every
step (a second, plain implementation of the law; it does not call the kernel). If it
agrees with the simulation, everything but the contact is the same in both engines, and
the difference of the full MuJoCo model lies in its pads and Coulomb friction. Its
``rolling`` chooses what the wheel may roll along:

- ``"body"``: eq. 30 as the simulation has it, the wheel velocity with its component along
  the unit's y axis removed, then projected onto the ground;
- ``"heading"``: projected onto the ground first, then its component along the wheel's
  heading (the unit's y axis projected onto the ground) removed, which is what the pad of
  :mod:`.engine` does by sliding freely along y.

The two differ only when the unit's y axis is tilted out of the ground plane (pitched by
the drop, turned about B–C) and the wheel moves vertically: eq. 30 then keeps a part of
the vertical velocity as sliding along the heading, and friction acts on it.

Slow (Python at every step) and used only by bench/validate.py, on the cases outside the
tolerances.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import InputError, checked_number
from ..simulation.run import ContactLaw
from .engine import (
    DropCase,
    EngineSettings,
    model_xml,
    mujoco_drop,
    static_loads,
    tilt_about_bc,
)

ROLLING = ("body", "heading")
DIAGNOSIS_TIMESTEP_S = 5.0e-6
"""Time step of :func:`rigid_unit_with_tyre_law` [s]."""


def coulomb(law: ContactLaw) -> ContactLaw:
    """The contact law with the friction of eq. 28–31 made Coulomb's at its breakaway level
    c_brk, MuJoCo's: no Stribeck drop (F_C = 1, c_v = 0) and no viscous part (f = 0)."""
    return ContactLaw(stiffness_n_per_m=law.stiffness_n_per_m, damping_ns_per_m=law.damping_ns_per_m,
                      coulomb_level=1.0, viscous_s_per_m=0.0, velocity_threshold_m_per_s=law.velocity_threshold_m_per_s,
                      transition_s_per_m=0.0, breakaway_coefficient=law.breakaway_coefficient)


def rigid_unit_with_tyre_law(case: DropCase, law: ContactLaw, rolling: str = "body",
                             timestep_s: float = DIAGNOSIS_TIMESTEP_S, run_length_s: float = 2.0) -> float:
    """ϕ2 [deg] (90 on rollover) of the drop in MuJoCo's rigid unit with the tyre forces of
    ``law`` (eq. 27–31) applied at the pivots, the wheel rolling along ``rolling``.

    The ground under each set is the static compression N/k below the pivot, under B
    stepped down by d at t = 0 (the simulation's start); N_A, N_B are MuJoCo's static loads.
    The forces are explicit, and Euler's error first order in ``timestep_s``: at the
    default 5·10⁻⁶ s ϕ2 lies within 0.001° of the zero-step limit on the matrix's cases,
    also within a degree of rollover, where coarser steps are not yet converged.
    """
    if rolling not in ROLLING:
        raise InputError("rolling", "must be body or heading")
    dt = checked_number("timestep_s", timestep_s, minimum=0.0)
    checked_number("run_length_s", run_length_s, minimum=0.0)
    xml = re.sub(r'<body name="pad_.*?</body>', "", model_xml(case, EngineSettings(dt, 1.0)), flags=re.DOTALL)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    n_a, n_b, _ = static_loads(model, data)
    k, c = law.stiffness_n_per_m, law.damping_ns_per_m
    grounds = (n_a / k, n_b / k - case.drop_m)
    f_c, f_viscous, v_th, c_v, c_brk = (law.coulomb_level, law.viscous_s_per_m, law.velocity_threshold_m_per_s,
                                        law.transition_s_per_m, law.breakaway_coefficient)
    sticking_level = f_c + (1.0 - f_c) * math.exp(-c_v * v_th) + f_viscous * v_th
    site = {name: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name) for name in ("pivot_A", "pivot_B", "coupling")}
    unit, gear_a, gear_b = (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
                            for name in ("unit", "gear_A", "gear_B"))
    wheels = ((site["pivot_A"], gear_a, grounds[0]), (site["pivot_B"], gear_b, grounds[1]))
    steps = math.ceil(run_length_s / dt)
    points = np.empty((steps, 4, 3))
    velocity = np.zeros(6)
    heading_mode = rolling == "heading"
    for step in range(steps):
        mujoco.mj_step1(model, data)
        rotation = data.xmat[unit]
        rx, ry, rz = float(rotation[1]), float(rotation[4]), float(rotation[7])
        if heading_mode:
            norm = math.hypot(rx, ry)
            rx, ry, rz = rx / norm, ry / norm, 0.0
        for site_id, body, ground in wheels:
            mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site_id, velocity, 0)
            vx, vy, vz = float(velocity[3]), float(velocity[4]), float(velocity[5])
            compression = ground - float(data.site_xpos[site_id][2])
            fz = 0.0
            if compression >= 0.0:
                fz = max(0.0, k * compression - c * vz)
            fx = fy = 0.0
            if fz > 0.0 and c_brk != 0.0:
                along = vx * rx + vy * ry + vz * rz
                sx, sy = vx - along * rx, vy - along * ry
                speed = math.hypot(sx, sy)
                if speed >= v_th:
                    decay = (1.0 - f_c) * math.exp(-c_v * speed)
                    gain = c_brk * fz * (f_c + decay + f_viscous * speed) / speed
                else:
                    gain = c_brk * fz * sticking_level / v_th
                fx, fy = -gain * sx, -gain * sy
            data.xfrc_applied[body, 0] = fx
            data.xfrc_applied[body, 1] = fy
            data.xfrc_applied[body, 2] = fz
        mujoco.mj_step2(model, data)
        points[step, 0] = data.site_xpos[site["pivot_A"]]
        points[step, 1] = data.site_xpos[site["pivot_B"]]
        points[step, 2] = data.site_xpos[site["coupling"]]
        points[step, 3] = data.subtree_com[unit]
    total, m_b = model.body_subtreemass[unit], model.body_mass[gear_b]
    cg_ga = (total * points[:, 3] - m_b * points[:, 1]) / (total - m_b)
    phi = tilt_about_bc(points[:, 0], points[:, 1], points[:, 2], cg_ga, case.field)
    over = np.nonzero(phi > 0.5 * math.pi)[0]
    return 90.0 if over.size else math.degrees(float(phi.max()))


@dataclass(frozen=True)
class Explanation:
    """One case's ϕ2 [deg] taken apart, from the simulation to MuJoCo.

    ``simulation_deg`` the project's simulation; ``simulation_coulomb_deg`` the same with
    the friction made Coulomb's (:func:`coulomb`); ``rigid_unit_deg`` MuJoCo's rigid unit
    under the simulation's own tyre law (:func:`rigid_unit_with_tyre_law`, rolling
    "body"); ``rigid_unit_heading_coulomb_deg`` MuJoCo's rigid unit with Coulomb friction
    and the wheel rolling along its heading, the two choices of the pad model;
    ``mujoco_deg`` the full MuJoCo model on the matrix's settings, ``mujoco_fine_deg`` on
    :func:`fine_settings`.
    """

    simulation_deg: float
    simulation_coulomb_deg: float
    rigid_unit_deg: float
    rigid_unit_heading_coulomb_deg: float
    mujoco_deg: float
    mujoco_fine_deg: float

    @property
    def fine_minus_simulation(self) -> float:
        """MuJoCo on the finer settings against the simulation [deg]."""
        return self.mujoco_fine_deg - self.simulation_deg

    @property
    def settings_part(self) -> float:
        """What MuJoCo's matrix settings contribute against the finer ones [deg]."""
        return self.mujoco_deg - self.mujoco_fine_deg

    @property
    def rigid_unit_minus_simulation(self) -> float:
        """What the rigid unit, the field and the reading of ϕ contribute [deg]."""
        return self.rigid_unit_deg - self.simulation_deg

    @property
    def friction_part(self) -> float:
        """What the regularised friction of eq. 28–31 against Coulomb's contributes [deg]."""
        return self.simulation_coulomb_deg - self.simulation_deg

    @property
    def rolling_part(self) -> float:
        """What rolling along the heading instead of eq. 30's body axis contributes [deg]."""
        return self.rigid_unit_heading_coulomb_deg - self.simulation_coulomb_deg

    @property
    def remainder(self) -> float:
        """What is left for the pads and MuJoCo's contact themselves, on the finer
        settings [deg]."""
        return self.mujoco_fine_deg - self.rigid_unit_heading_coulomb_deg


def fine_settings(settings: EngineSettings, damping_ns_per_m: float) -> EngineSettings:
    """A quarter of the time step and the lightest pad the explicit damper then allows
    (time step · c)."""
    step = settings.timestep_s / 4.0
    return EngineSettings(timestep_s=step, pad_mass_kg=step * damping_ns_per_m,
                          contact_impedance=settings.contact_impedance,
                          contact_time_constant_steps=settings.contact_time_constant_steps)


def explain(case: DropCase, law: ContactLaw, settings: EngineSettings, simulation_deg: float,
            simulation_coulomb_deg: float, mujoco_deg: float, run_length_s: float = 2.0) -> Explanation:
    """The case taken apart (:class:`Explanation`): ``law`` is the simulation's contact law
    of the case, ``settings`` MuJoCo's in the matrix, the three ϕ2 [deg] those already run
    for it."""
    fine = mujoco_drop(case, fine_settings(settings, law.damping_ns_per_m), run_length_s)
    return Explanation(
        simulation_deg=simulation_deg, simulation_coulomb_deg=simulation_coulomb_deg,
        rigid_unit_deg=rigid_unit_with_tyre_law(case, law, "body", run_length_s=run_length_s),
        rigid_unit_heading_coulomb_deg=rigid_unit_with_tyre_law(case, coulomb(law), "heading",
                                                                run_length_s=run_length_s),
        mujoco_deg=mujoco_deg, mujoco_fine_deg=fine.phi2_deg)
