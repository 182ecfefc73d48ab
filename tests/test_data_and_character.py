import json
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from mhc_core import paths
from mhc_core.motion.clip import ClipFormatError, load_clip
from mhc_core.sim.character import PhysicsConfig, build_model, hinge_names, joint_limits
from mhc_core.skeleton import BODY_NAMES, N_DOF


def run_cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "mhc_core.cli", *args], capture_output=True, text=True, env=env)


def test_data_check_reports_all_clips():
    r = run_cli("data", "check", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["clips"] == 87 and out["frames"] == 11488
    assert out["character"].endswith("amp_humanoid_sword_shield.xml")


def test_data_check_explains_missing_data(tmp_path):
    import os

    r = run_cli("data", "check", "--json", env={**os.environ, "MHC_DATA_DIR": str(tmp_path)})
    assert r.returncode == 1
    out = json.loads(r.stdout)
    assert "ase/data/motions/reallusion_sword_shield" in out["missing"][0]


def test_model_is_adapted_for_pd_control(model):
    assert model.nu == N_DOF == 31 and model.nq == 38
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert np.all(model.jnt_stiffness == 0) and np.all(model.dof_damping == 0)
    assert np.all(model.actuator_gear[:, 0] == 1)
    names = hinge_names()
    for a in range(model.nu):  # actuators follow DoF order, mapped by name
        assert model.actuator(a).name == names[a]
        assert model.actuator_trnid[a, 0] == a + 1
    kp = dict(zip(names, model.actuator_gainprm[:, 0]))
    kd = dict(zip(names, -model.actuator_biasprm[:, 2]))
    assert kp["abdomen_x"] == 1000 and kd["abdomen_x"] == 100 and kp["right_knee"] == 500 and kd["neck_z"] == 10
    floor = model.geom("floor")
    assert floor.condim[0] == 3 and model.geom_matid[floor.id] >= 0
    assert [model.body(i).name for i in range(1, model.nbody)] == list(BODY_NAMES)


def test_timestep_is_configuration():
    m = build_model(PhysicsConfig(control_hz=30, substeps=2))
    assert m.opt.timestep == pytest.approx(1 / 60)


def test_joint_ranges_cover_every_clip(lib, model):
    lim = joint_limits(model)
    dof = np.concatenate([f.dof for f in lib.features])
    assert np.all(dof >= lim[:, 0] - 1e-9) and np.all(dof <= lim[:, 1] + 1e-9)
    orig = joint_limits(build_model(PhysicsConfig(widen_ranges=False)))
    assert (np.any(dof < orig[:, 0]) or np.any(dof > orig[:, 1])), "the MJCF's own ranges are exceeded by the clips"


def test_bad_clip_files_give_clear_errors(tmp_path):
    bad = tmp_path / "broken.npy"
    bad.write_bytes(b"not numpy")
    with pytest.raises(ClipFormatError, match="broken.npy"):
        load_clip(bad)
    good = np.load(paths.clip_files()[0], allow_pickle=True).item()
    del good["root_translation"]
    np.save(tmp_path / "missing.npy", good, allow_pickle=True)
    with pytest.raises(ClipFormatError, match="missing field 'root_translation'"):
        load_clip(tmp_path / "missing.npy")
    good = np.load(paths.clip_files()[0], allow_pickle=True).item()
    good["rotation"]["arr"] = good["rotation"]["arr"].copy()
    good["rotation"]["arr"][3, 2, 1] = np.nan
    np.save(tmp_path / "nan.npy", good, allow_pickle=True)
    with pytest.raises(ClipFormatError, match="rotation.arr.*NaN"):
        load_clip(tmp_path / "nan.npy")
