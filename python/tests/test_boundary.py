"""The Python boundary: arguments named in every error, exact documented option names
(no undocumented aliases, case-sensitive), and `simulate`'s schedule and divergence."""

from __future__ import annotations

import numpy as np
import pytest

import limbkin


@pytest.fixture(scope="module")
def puma() -> limbkin.Robot:
    return limbkin.robots.puma560()


@pytest.fixture(scope="module")
def panda() -> limbkin.Robot:
    return limbkin.Robot.from_urdf("tests/models/panda.urdf", base="panda_link0", tip="panda_hand")


def test_random_configuration_names_a_bad_count(puma: limbkin.Robot) -> None:
    with pytest.raises(ValueError, match=r"n: expected a number of configurations >= 0, got -1"):
        puma.random_configuration(-1)
    for bad in (2.5, "3", True):
        with pytest.raises(TypeError, match="n: expected an integer"):
            puma.random_configuration(bad)  # type: ignore[arg-type]
    assert puma.random_configuration(0).shape == (0, 6)
    assert puma.random_configuration(np.int64(2), seed=1).shape == (2, 6)


def test_a_frame_that_is_not_a_string_is_named(puma: limbkin.Robot) -> None:
    q = np.zeros(6)
    calls = [lambda: puma.fk(q, frame=3), lambda: puma.jacobian(q, frame=3),
             lambda: puma.fk_jacobian(q, frame=3), lambda: puma.singular_values(q, frame=3),
             lambda: puma.manipulability(q, frame=3.5), lambda: puma.ik(np.eye(4), frame=3),
             lambda: puma.wrench_torques(q, np.zeros(6), frame=b"tip")]
    for call in calls:
        with pytest.raises(TypeError, match="frame: expected a frame name \\(str\\) or None, got "):
            call()
    with pytest.raises(KeyError, match="nope"):
        puma.fk(q, frame="nope")


def test_a_bad_f_ext_reference_is_reported_as_f_ext_reference(puma: limbkin.Robot) -> None:
    q = np.zeros(6)
    wrench = {puma.frame_names[-1]: np.ones(6)}
    with pytest.raises(ValueError, match=r'^f_ext_reference: expected "local", "world"'):
        puma.rnea(q, q, q, f_ext=wrench, f_ext_reference="bogus")
    with pytest.raises(ValueError, match=r'^reference: expected'):
        puma.jacobian(q, reference="bogus")


def test_boolean_arrays_are_not_configurations(puma: limbkin.Robot) -> None:
    with pytest.raises(TypeError, match="q: expected real numbers, got booleans"):
        puma.fk(np.ones(6, dtype=bool))
    with pytest.raises(TypeError, match="qd: expected real numbers, got booleans"):
        puma.rnea(np.zeros(6), [True] * 6, np.zeros(6))


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda r, q: r.jacobian(q, reference="lwa"), "reference: expected"),
        (lambda r, q: r.jacobian(q, reference="WORLD"), "reference: expected"),
        (lambda r, q: r.jacobian(q, reference="Local"), "reference: expected"),
        (lambda r, q: r.simulate(q, q, 0.01, 1e-3, method="euler"), "method: expected"),
        (lambda r, q: r.simulate(q, q, 0.01, 1e-3, method="RK4"), "method: expected"),
        (lambda r, q: r.minv(q, method="ABA"), "method: expected"),
        (lambda r, q: limbkin.Robot.from_dh([{"type": "R", "a": 1, "alpha": 0, "d": 0, "theta": 0}],
                                            convention="craig"), "convention"),
    ],
)
def test_only_the_documented_option_names_are_accepted(puma: limbkin.Robot, call, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        call(puma, np.zeros(6))


def test_controller_options_without_a_controller_are_an_error(puma: limbkin.Robot) -> None:
    q = np.zeros(6)
    for kwargs in ({"kp": 100.0}, {"kd": 1.0, "q_ref": q}, {"qd_ref": q}):
        with pytest.raises(ValueError, match='only for torque="pd" or "computed_torque"'):
            puma.simulate(q, q, 0.01, 1e-3, **kwargs)
        with pytest.raises(ValueError, match="only for"):
            puma.simulate(q, q, 0.01, 1e-3, torque=np.zeros(6), **kwargs)


def test_the_last_step_is_shortened_to_end_at_t_end(panda: limbkin.Robot) -> None:
    q = panda.random_configuration(seed=2)
    qd = np.full(7, 0.3)
    run = panda.simulate(q, qd, 0.0105, 1e-3)
    assert run["t"].shape == (12,)
    np.testing.assert_allclose(run["t"][-2:], [0.010, 0.0105], rtol=0, atol=1e-15)
    # the same as 10 steps of 1 ms then one of 0.5 ms, run separately
    ten = panda.simulate(q, qd, 0.010, 1e-3)
    half = panda.simulate(ten["q"][-1], ten["qd"][-1], 0.0005, 0.0005)
    np.testing.assert_array_equal(run["q"][:11], ten["q"])
    np.testing.assert_allclose(run["q"][-1], half["q"][-1], rtol=0, atol=1e-15)
    # a t_end that is a whole number of steps up to rounding takes no extra step
    assert panda.simulate(q, qd, 0.3, 0.1)["t"].shape == (4,)
    assert panda.simulate(q, qd, 0.0, 1e-3)["t"].shape == (1,)


@pytest.mark.parametrize("method", ["rk4", "semi_implicit_euler"])
@pytest.mark.parametrize("every", [1, 3, 7, 100, 1000])
def test_record_every_keeps_the_samples_of_the_full_run(panda: limbkin.Robot, method: str, every: int) -> None:
    q = panda.random_configuration(seed=3)
    qd = np.linspace(-0.5, 0.5, 7)
    full = panda.simulate(q, qd, 0.2, 1e-3, method=method, torque="computed_torque", kp=50.0, kd=10.0, q_ref=q)
    kept = panda.simulate(q, qd, 0.2, 1e-3, method=method, torque="computed_torque", kp=50.0, kd=10.0,
                          q_ref=q, record_every=every)
    rows = sorted(set(range(0, 201, every)) | {200})
    assert kept["t"].shape == (len(rows),)
    for key in ("t", "q", "qd", "qdd", "tau"):
        np.testing.assert_array_equal(kept[key], full[key][rows])
    with pytest.raises(ValueError, match="record_every: expected an integer >= 1, got 0"):
        panda.simulate(q, qd, 0.2, 1e-3, record_every=0)


def test_a_diverging_simulation_raises_with_its_time_and_state(panda: limbkin.Robot) -> None:
    q = panda.random_configuration(seed=1)
    with pytest.raises(limbkin.SimulationError, match=r"the simulation diverged at t = [0-9.e-]+: qdd became "
                       r"non-finite at q = \[") as info:
        panda.simulate(q, np.zeros(7), 1.0, 1e-2, torque="pd", kp=1e6, kd=1e3, q_ref=q + 0.1)
    assert isinstance(info.value, limbkin.LimbkinError)
    t = float(str(info.value).split("t = ")[1].split(":")[0])
    assert 0.0 < t < 1.0
    # a torque callback returning NaN is bad output of the user's function: named as such
    with pytest.raises(ValueError, match=r"torque\(t, q, qd\): NaN or inf"):
        panda.simulate(q, np.zeros(7), 0.01, 1e-3, method="semi_implicit_euler",
                       torque=lambda t, q, qd: np.full(7, np.nan if t >= 0.005 else 0.0))


@pytest.mark.parametrize("kwargs, message", [
    ({"t_end": -1.0}, "t_end: expected a finite time >= 0, got -1"),
    ({"t_end": float("nan")}, "t_end: expected a finite time"),
    ({"dt": 0.0}, "dt: expected a finite step > 0, got 0"),
    ({"dt": -1e-3}, "dt: expected a finite step > 0"),
    ({"dt": float("inf")}, "dt: expected a finite step > 0"),
])
def test_bad_times_are_named(puma: limbkin.Robot, kwargs: dict, message: str) -> None:
    args = {"t_end": 0.01, "dt": 1e-3, **kwargs}
    with pytest.raises(ValueError, match=message):
        puma.simulate(np.zeros(6), np.zeros(6), args["t_end"], args["dt"])
