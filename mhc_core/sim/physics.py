"""N humanoids in one (N, nstate) array, stepped by persistent `mujoco.rollout` threads.

After each control step, body positions, orientations and rotation matrices come from an exact
kinematics pass (3 us per humanoid); body velocities and actuator forces from the frame sensors
of the last substep (one physics substep old, which only velocities tolerate).
"""
from __future__ import annotations

import copy
import ctypes
from dataclasses import dataclass, fields
from functools import cached_property
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout

from mhc_core import kernels
from mhc_core import rotations as R
from mhc_core.sim.character import PhysicsConfig, SensorLayout, build_skeleton_model, sensor_layout

STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS
BLOWUP_QVEL = 1e3  # rad/s or m/s: anything beyond is a diverged simulation


def _mj_kinematics():
    """MuJoCo's mj_kinematics from the library the bindings load, for compiled loops
    (kernels.kinematics_into): a Python loop over 128 humanoids cost as much as the kinematics."""
    libs = sorted(Path(mujoco.__file__).parent.glob("libmujoco.so*"))
    if not libs:
        raise ImportError(f"no libmujoco.so* beside {mujoco.__file__}: the mujoco wheel's shared library is needed")
    fn = ctypes.CDLL(str(libs[-1])).mj_kinematics
    fn.argtypes, fn.restype = [ctypes.c_size_t, ctypes.c_size_t], None
    return fn


_MJ_KINEMATICS = _mj_kinematics()


def _skeleton_of(model: mujoco.MjModel, cfg: PhysicsConfig) -> mujoco.MjModel:
    """The readout's model: cfg's skeleton alone when `model` is cfg's character (its body tree and
    joints the same numbers), else `model` itself."""
    skeleton = build_skeleton_model(cfg)
    same = skeleton.nq == model.nq and skeleton.nbody == model.nbody and all(
        np.array_equal(getattr(skeleton, k), getattr(model, k))
        for k in ("body_parentid", "body_pos", "body_quat", "body_jntadr", "body_jntnum", "jnt_type", "jnt_qposadr",
                  "jnt_axis", "jnt_pos", "qpos0"))
    return skeleton if same else model


@dataclass
class BodyState:
    """Per-humanoid kinematic readout, float64, xyzw quaternions.

    The rotation matrices and the heading frame are derived once here and shared by the
    observations, the rewards and the terminations (each converted quaternions on its own before)."""

    qpos: np.ndarray  # (N, 38)
    qvel: np.ndarray  # (N, 37)
    body_pos: np.ndarray  # (N, 17, 3)
    body_rot: np.ndarray  # (N, 17, 4)
    body_linvel: np.ndarray  # (N, 17, 3)
    body_angvel: np.ndarray  # (N, 17, 3)
    actuator_force: np.ndarray  # (N, 31)
    body_mat: np.ndarray | None = None  # (N, 17, 3, 3); from body_rot when not given (MuJoCo's xmat in read())

    def __post_init__(self):
        if self.body_mat is None:
            self.body_mat = R.quat_to_matrix(self.body_rot)

    @cached_property
    def heading_turn(self) -> np.ndarray:
        """(N,) complex: the rotation by minus each root's heading (world -> heading frame), for R.turn_xy."""
        fwd = self.body_mat[:, 0, :, 0]  # the root's x axis
        return R.yaw_turn(-np.arctan2(fwd[:, 1], fwd[:, 0]))

    @cached_property
    def heading_cos_sin(self) -> tuple[np.ndarray, np.ndarray]:
        """heading_turn as two contiguous float64 arrays (real, imaginary parts), as the compiled
        kernels take it."""
        turn = self.heading_turn
        return np.ascontiguousarray(turn.real), np.ascontiguousarray(turn.imag)

    @cached_property
    def local_pos(self) -> np.ndarray:
        """(N, 17, 3) body positions relative to the root, in its heading frame (q^l)."""
        return R.turn_xy(self.body_pos - self.body_pos[:, :1], self.heading_turn[:, None])

    def with_rows(self, ids: np.ndarray, rows: "BodyState") -> "BodyState":
        """A copy with rows `ids` replaced by `rows` (the state after some humanoids reset)."""
        def put(a, b):
            a = a.copy()
            a[ids] = b
            return a
        return BodyState(*(put(getattr(self, f.name), getattr(rows, f.name)) for f in fields(self)))


class BatchedPhysics:
    def __init__(self, model: mujoco.MjModel, n: int, cfg: PhysicsConfig, nthread: int = 2):
        self.model, self.n, self.cfg = model, n, cfg
        self.nthread = max(1, nthread)
        self.nstate = mujoco.mj_stateSize(model, STATE_SPEC)
        self.layout: SensorLayout = sensor_layout()
        self._datas = [mujoco.MjData(model) for _ in range(self.nthread)]
        # set_state's mj_forward, on a copy without constraints: what it reads (the sensors, the
        # state) depends on none, and the contact solve of a fallen pose was 3/4 of its 46 us
        self._pose_model = copy.deepcopy(model)
        self._pose_model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
        self._kin = mujoco.MjData(self._pose_model)
        self._skeleton = _skeleton_of(model, cfg)
        self._skeleton_data = mujoco.MjData(self._skeleton)
        # Views of the readout's buffers, for the compiled kinematics loop (bodies from 1: 0 is the world)
        d = self._skeleton_data
        self._kin_io = (d.qpos, d.xpos, d.xquat, d.xmat)
        self._rollout = rollout.Rollout(nthread=self.nthread) if self.nthread > 1 else None
        self.state = np.zeros((n, self.nstate))
        # skip_checks: our shapes are fixed, so the wrapper's checks (80 us a call) and allocations go
        self._models = [model] * n
        self._out_state = np.zeros((n, cfg.substeps, self.nstate))
        self._out_sensors = np.zeros((n, cfg.substeps, model.nsensordata))
        self._sensors = np.zeros((n, model.nsensordata))
        self._qpos = slice(1, 1 + model.nq)
        self._qvel = slice(1 + model.nq, 1 + model.nq + model.nv)
        self.set_state(np.arange(n), np.tile(model.qpos0, (n, 1)), np.zeros((n, model.nv)))

    def close(self) -> None:
        if self._rollout is not None:
            self._rollout.close()
            self._rollout = None

    # -- state -----------------------------------------------------------------------------
    def set_state(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        d = self._kin
        for k, i in enumerate(ids):
            # What mj_resetData would give for what mj_forward reads here (it cleared all of MjData,
            # a third of this loop): nothing else of it is ever set
            d.time = 0.0
            d.qacc_warmstart[:] = 0.0
            d.qpos[:] = qpos[k]
            d.qvel[:] = qvel[k]
            d.ctrl[:] = qpos[k][7:]
            mujoco.mj_forward(self._pose_model, d)
            mujoco.mj_getState(self._pose_model, d, self.state[i], STATE_SPEC)
            self._sensors[i] = d.sensordata

    @property
    def qpos(self) -> np.ndarray:
        return self.state[:, self._qpos]

    @property
    def qvel(self) -> np.ndarray:
        return self.state[:, self._qvel]

    # -- stepping --------------------------------------------------------------------------
    def step(self, ctrl: np.ndarray) -> np.ndarray:
        """Hold PD targets `ctrl` (N, nu) for the configured substeps. Returns a bool (N,) of blow-ups."""
        ctrl = np.ascontiguousarray(np.broadcast_to(ctrl[:, None, :], (self.n, self.cfg.substeps, self.model.nu)),
                                    dtype=np.float64)
        if self._rollout is not None:
            self._rollout.rollout(self._models, self._datas, self.state, ctrl, nstep=self.cfg.substeps, skip_checks=True,
                                  state=self._out_state, sensordata=self._out_sensors)
        else:
            rollout.rollout(self._models, self._datas, self.state, ctrl, nstep=self.cfg.substeps, skip_checks=True,
                            state=self._out_state, sensordata=self._out_sensors)
        bad = np.empty(self.n, bool)
        kernels.finish_step(self._out_state, self._out_sensors, self.state, self._sensors, self._qvel.start,
                            self._qvel.stop, BLOWUP_QVEL, 0.5 * self.cfg.control_dt, bad)
        return bad

    def read(self, ids: np.ndarray | None = None) -> BodyState:
        """The state of all humanoids, or of rows `ids` only (after a partial reset)."""
        # all rows: copies of slices (a gather over arange cost 10 us an array)
        rows = slice(None) if ids is None else np.asarray(ids)
        n, lay = (self.n if ids is None else len(rows)), self.layout
        pos = np.empty((n, 17, 3))
        quat = np.empty((n, 17, 4))
        mat = np.empty((n, 17, 9))
        qpos = _owned(self.state[rows, self._qpos])
        kernels.kinematics_into(_MJ_KINEMATICS, self._skeleton._address, self._skeleton_data._address, qpos,
                                *self._kin_io, pos, quat, mat)
        s = _owned(self._sensors[rows])
        return BodyState(
            qpos=qpos, qvel=_owned(self.state[rows, self._qvel]), body_pos=pos, body_rot=quat,
            body_linvel=s[:, lay.linvel].reshape(n, 17, 3), body_angvel=s[:, lay.angvel].reshape(n, 17, 3),
            actuator_force=s[:, lay.actuator_force], body_mat=mat.reshape(n, 17, 3, 3),
        )


def _owned(a: np.ndarray) -> np.ndarray:
    """a, or a copy when it is a view into another array (a BodyState never aliases the physics')."""
    return a if a.base is None else a.copy()
