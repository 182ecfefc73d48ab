"""The sword-and-shield MJCF adapted for PD control in MuJoCo (see docs/physics-reference traps).

- joint `stiffness`/`damping` become PD gains of position actuators (passive springs removed);
- one position actuator per hinge, gear 1, in DoF order (the file's motors order hips x, z, y);
- `implicitfast` integration (actuator kv is unstable with Euler at these steps);
- joint ranges widened to cover every clip (config/joint_ranges.yaml, checked by a test);
- a floor with friction (condim 3) and a material that renders;
- frame sensors for every body, read back from `mujoco.rollout` without extra passes.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import mujoco
import numpy as np
import yaml

from mhc_core import paths
from mhc_core.skeleton import BODY_NAMES, N_DOF

CONFIG_DIR = Path(__file__).resolve().parents[1] / "resources"


@dataclass(frozen=True)
class PhysicsConfig:
    control_hz: float = 30.0
    # 2 x 1/60 s blew up in 131 of 12,800 random-action steps, 3 x 1/90 s in 8, 4 x 1/120 s in none
    # (mhc bench env --stability); stability matters more than the 2x physics cost.
    substeps: int = 4
    floor_friction: float = 1.0
    widen_ranges: bool = True

    @property
    def timestep(self) -> float:
        return 1.0 / (self.control_hz * self.substeps)

    @property
    def control_dt(self) -> float:
        return 1.0 / self.control_hz


def widened_ranges_deg() -> dict[str, list[float]]:
    with open(CONFIG_DIR / "joint_ranges.yaml") as f:
        return yaml.safe_load(f)["ranges_deg"]


# Sensor layout (per body): framepos 3, framequat 4 (wxyz), framelinvel 3, frameangvel 3.
SENSOR_KINDS = (("framepos", 3), ("framequat", 4), ("framelinvel", 3), ("frameangvel", 3))


@dataclass(frozen=True)
class SensorLayout:
    pos: slice
    quat: slice
    linvel: slice
    angvel: slice
    actuator_force: slice
    size: int


def sensor_layout(n_bodies: int = len(BODY_NAMES), n_act: int = N_DOF) -> SensorLayout:
    sl, start = [], 0
    for _, width in SENSOR_KINDS:
        sl.append(slice(start, start + width * n_bodies))
        start += width * n_bodies
    act = slice(start, start + n_act)
    return SensorLayout(*sl, act, act.stop)


def build_spec(cfg: PhysicsConfig = PhysicsConfig(), mjcf: Path | None = None) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(str(mjcf or paths.character_file()))
    spec.option.timestep = cfg.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    _add_floor_material(spec, cfg)
    ranges = widened_ranges_deg() if cfg.widen_ranges else {}
    hinges = [j for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE]
    gains = {}
    for j in hinges:
        gains[j.name] = (float(j.stiffness[0]) if np.ndim(j.stiffness) else float(j.stiffness), float(j.damping[0]) if np.ndim(j.damping) else float(j.damping))
        j.stiffness = 0.0 if not np.ndim(j.stiffness) else [0.0] * len(j.stiffness)
        j.damping = 0.0 if not np.ndim(j.damping) else [0.0] * len(j.damping)
        if j.name in ranges:  # the spec holds angles in the file's unit (degrees here)
            j.range = ranges[j.name] if spec.compiler.degree else np.deg2rad(ranges[j.name])
    for a in list(spec.actuators):
        spec.delete(a)
    for s in list(spec.sensors):
        spec.delete(s)
    for j in hinges:
        kp, kd = gains[j.name]
        act = spec.add_actuator(name=j.name, target=j.name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=kp, kv=kd)
        act.gear[0] = 1.0
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    for kind, _ in SENSOR_KINDS:
        for b in BODY_NAMES:
            s = spec.add_sensor(name=f"{kind}_{b}", type=getattr(mujoco.mjtSensor, f"mjSENS_{kind.upper()}"),
                                objtype=mujoco.mjtObj.mjOBJ_XBODY, objname=b)
    for j in hinges:
        spec.add_sensor(name=f"force_{j.name}", type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
                        objtype=mujoco.mjtObj.mjOBJ_ACTUATOR, objname=j.name)
    return spec


def _add_floor_material(spec: mujoco.MjSpec, cfg: PhysicsConfig) -> None:
    spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                     rgb1=[0.45, 0.5, 0.55], rgb2=[0.3, 0.34, 0.38], width=512, height=512, mark=mujoco.mjtMark.mjMARK_EDGE,
                     markrgb=[0.8, 0.8, 0.8])
    spec.add_material(name="grid", texrepeat=[1, 1], texuniform=True, reflectance=0.0).textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
                     rgb1=[0.6, 0.75, 0.9], rgb2=[0.1, 0.1, 0.15], width=64, height=64)
    floor = spec.geom("floor")
    floor.condim = 3
    floor.friction = [cfg.floor_friction, 0.005, 0.0001]
    spec.visual.headlight.ambient = [0.45, 0.45, 0.45]
    spec.visual.headlight.diffuse = [0.6, 0.6, 0.6]
    for g in spec.geoms:
        if g.name != "floor":
            g.rgba = [0.85, 0.6, 0.4, 1.0] if g.name not in ("sword_blade", "sword_hilt", "shield") else [0.7, 0.7, 0.75, 1.0]
    spec.worldbody.add_light(name="sun", pos=[0, 0, 6], dir=[0, 0.3, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, castshadow=0)


@lru_cache(maxsize=4)
def build_model(cfg: PhysicsConfig = PhysicsConfig()) -> mujoco.MjModel:
    model = build_spec(cfg).compile()
    assert model.nu == N_DOF and model.nq == 7 + N_DOF
    return model


@lru_cache(maxsize=4)
def build_skeleton_model(cfg: PhysicsConfig = PhysicsConfig()) -> mujoco.MjModel:
    """build_model(cfg)'s bodies and joints alone (no geoms, sites, actuators or sensors), for the
    readout's kinematics pass: mj_kinematics places geoms and sites too, a quarter of its time, and
    body poses depend on none of them (the same numbers bit for bit: tests/test_env_fast_paths.py).
    Inertias are copied from the full model, which infers them from the geoms."""
    full = build_model(cfg)
    spec = build_spec(cfg)
    for b in spec.bodies[1:]:
        i = mujoco.mj_name2id(full, mujoco.mjtObj.mjOBJ_BODY, b.name)
        b.explicitinertial = True
        b.mass, b.inertia, b.ipos, b.iquat = full.body_mass[i], full.body_inertia[i], full.body_ipos[i], full.body_iquat[i]
    for kind in ("geoms", "sites", "actuators", "sensors", "cameras", "lights"):
        for element in list(getattr(spec, kind)):
            spec.delete(element)
    return spec.compile()


def joint_limits(model: mujoco.MjModel) -> np.ndarray:
    """(31, 2) hinge ranges in radians, in DoF order."""
    return np.array(model.jnt_range[1:], dtype=np.float64)


def original_joint_limits() -> np.ndarray:
    """The MJCF's own (unwidened) hinge ranges, used to pick the Euler branch of clip rotations."""
    return joint_limits(build_model(PhysicsConfig(widen_ranges=False)))


def hinge_names() -> list[str]:
    model = build_model(PhysicsConfig(widen_ranges=False))
    return [model.joint(i).name for i in range(1, model.njnt)]
