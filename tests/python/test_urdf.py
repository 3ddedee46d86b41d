"""The leg's URDF (urdf/quadleg_leg.urdf, generated from leg/src/leg.rs) checked
with real tools: urdfdom's check_urdf accepts it, Pinocchio loads it, and at 20
seeded random q its foot position, joint-space mass matrix and gravity torques
equal the project's own FK, M and G, which `quadleg-leg terms` computes with the
Rust code itself (tests/python/leg.py is not the reference here)."""

import json
import shutil
import subprocess

import numpy as np
import pinocchio as pin
import pytest

from conftest import PLANT, ROOT

URDF = ROOT / "urdf" / "quadleg_leg.urdf"
# Built beside quadleg-plant by `cargo build --release --workspace --bins`.
LEG = PLANT.parent / "quadleg-leg"
N = 20
SEED = 12


def project_terms(qs):
    """FK, M and G from the Rust model at each q, and the leg they are of."""
    assert LEG.is_file(), f"{LEG} is missing: cargo build --release -p quadleg-gen --bins"
    out = subprocess.run(
        [str(LEG), "terms"],
        input=json.dumps({"q": [list(map(float, q)) for q in qs]}),
        capture_output=True,
        text=True,
        timeout=30,
        check=True,
    )
    reply = json.loads(out.stdout)
    return reply["leg"], reply["terms"]


@pytest.fixture(scope="module")
def model():
    model = pin.buildModelFromUrdf(str(URDF))
    return model


@pytest.fixture(scope="module")
def samples():
    rng = np.random.default_rng(SEED)
    qs = rng.uniform(-np.pi, np.pi, size=(N, 3))
    return qs, *project_terms(qs)


def test_check_urdf_accepts_it():
    tool = shutil.which("check_urdf")
    assert tool, "check_urdf is missing (apt-get install liburdfdom-tools; cargo xtask test installs it)"
    out = subprocess.run([tool, str(URDF)], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "robot name is: quadleg_leg" in out.stdout
    assert "Successfully Parsed XML" in out.stdout
    # One chain, root first: base_link → link1 → link2 → link3 → foot.
    tree = [line.split()[-1] for line in out.stdout.splitlines() if line.strip().startswith("child(")]
    assert tree == ["link1", "link2", "link3", "foot"], out.stdout


def test_pinocchio_loads_three_revolute_joints(model):
    # The universe, then the three joints in the order of q.
    assert list(model.names) == ["universe", "joint1", "joint2", "joint3"]
    assert model.nq == model.nv == 3
    assert all(j.shortname() == "JointModelRZ" for j in model.joints[1:])
    assert model.existFrame("foot") and model.existFrame("base_link")


def test_foot_position_is_the_projects_fk(model, samples):
    qs, _, terms = samples
    data = model.createData()
    foot = model.getFrameId("foot")
    worst = 0.0
    for q, t in zip(qs, terms):
        assert t["q"] == list(q)
        pin.framesForwardKinematics(model, data, q)
        worst = max(worst, np.abs(data.oMf[foot].translation - t["fk"]).max())
    print(f"max |FK_pinocchio - FK| over {N} q: {worst:.3e} m")
    assert worst < 1e-12


def test_mass_matrix_is_the_projects_m(model, samples):
    qs, _, terms = samples
    data = model.createData()
    worst = 0.0
    for q, t in zip(qs, terms):
        m = pin.crba(model, data, q)
        # crba fills the upper triangle only.
        m = np.triu(m) + np.triu(m, 1).T
        worst = max(worst, np.abs(m - np.array(t["m"])).max())
    print(f"max |M_pinocchio - M| over {N} q: {worst:.3e} kg m^2")
    assert worst < 1e-10


def test_gravity_torques_are_the_projects_g(model, samples):
    qs, leg, terms = samples
    # the model's gravity, as the plant holds it: along -x0, since x0 points up.
    assert leg["gravity"] == [-9.81, 0.0, 0.0]
    model.gravity.linear = np.array(leg["gravity"])
    data = model.createData()
    worst = 0.0
    for q, t in zip(qs, terms):
        g = pin.computeGeneralizedGravity(model, data, q)
        worst = max(worst, np.abs(g - t["g"]).max())
    print(f"max |G_pinocchio - G| over {N} q: {worst:.3e} N m")
    assert worst < 1e-10


def test_the_urdf_holds_the_legs_masses(model, samples):
    _, leg, _ = samples
    masses = [model.inertias[i].mass for i in range(1, 4)]
    assert masses == [link["mass"] for link in leg["links"]]
