"""The arithmetic on a walk's path (lnhd_cli/numerics.py): what numpy's BLAS and LAPACK calls
gave, to rounding, in an order that does not depend on the CPU; and the ZMP's sensor filter
(robot/zmp.py). That the walks are the same under other BLAS kernels .ci/run checks, by the
probe's digests under OPENBLAS_CORETYPE and NPY_DISABLE_CPU_FEATURES."""

import math

import numpy as np
import pytest

from lnhd_cli import numerics
from lnhd_cli.robot import zmp


@pytest.fixture
def rng():
    return np.random.default_rng(7)


@pytest.mark.parametrize("shapes", [((5,), (5,)), ((4, 5), (5,)), ((5,), (5, 3)), ((4, 5), (5, 3))])
def test_matmul_is_numpys_product_to_rounding(rng, shapes):
    a, b = (rng.normal(size=s) for s in shapes)
    assert numerics.matmul(a, b) == pytest.approx(a @ b, rel=1e-13, abs=1e-13)


def test_matmul_refuses_shapes_that_do_not_chain():
    with pytest.raises(ValueError, match=r"shapes \(2, 3\) and \(2, 3\) do not chain"):
        numerics.matmul(np.ones((2, 3)), np.ones((2, 3)))


def test_a_sum_is_the_same_bits_however_the_array_was_made(rng):
    """The order of a product's sum depends on the shapes only: a row and its copy give one
    value, to the bit."""
    a, b = rng.normal(size=(3, 17)), rng.normal(size=17)
    first = numerics.matmul(a, b)
    again = numerics.matmul(np.ascontiguousarray(a.copy()), b.copy())
    assert first.tobytes() == again.tobytes()


def test_convolve_is_numpys_full_convolution(rng):
    x, h = rng.normal(size=40), rng.normal(size=7)
    assert numerics.convolve(x, h) == pytest.approx(np.convolve(x, h), abs=1e-12)
    with pytest.raises(ValueError, match="non-empty"):
        numerics.convolve([], h)


def test_solve_and_inverse_are_lapacks_to_rounding(rng):
    a = rng.normal(size=(6, 6)) + 3 * np.eye(6)
    b = rng.normal(size=6)
    assert numerics.solve(a, b) == pytest.approx(np.linalg.solve(a, b), rel=1e-10)
    assert numerics.solve(a, np.eye(6)) == pytest.approx(np.linalg.inv(a), rel=1e-9, abs=1e-12)
    assert numerics.inverse(a) @ a == pytest.approx(np.eye(6), abs=1e-12)


def test_a_singular_matrix_is_refused_and_its_damped_inverse_is_least_squares():
    singular = np.array([[1.0, 2.0], [2.0, 4.0]])
    with pytest.raises(numerics.SingularMatrix, match="a 2 x 2 matrix without an inverse"):
        numerics.inverse(singular)
    pseudo = numerics.least_squares_inverse(singular)
    assert pseudo == pytest.approx(np.linalg.pinv(singular), abs=1e-5)


def test_the_riccati_solution_is_scipys_and_solves_the_equation():
    from scipy.linalg import solve_discrete_are

    dt, zc, g = 1 / 240, 0.3, 9.81
    a = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])
    b = np.array([[dt ** 3 / 6], [dt * dt / 2], [dt]])
    c = np.array([[1, 0, -zc / g]])
    at = np.block([[np.eye(1), c @ a], [np.zeros((3, 1)), a]])
    bt = np.vstack([c @ b, b])
    q = np.zeros((4, 4))
    q[0, 0] = 1.0
    p = numerics.solve_discrete_are(at, bt, q, [[1e-6]])
    assert p == pytest.approx(solve_discrete_are(at, bt, q, np.array([[1e-6]])), rel=1e-9)
    gain = np.linalg.solve(1e-6 + bt.T @ p @ bt, bt.T @ p @ at)
    residual = at.T @ p @ at - at.T @ p @ bt @ gain + q - p
    assert np.abs(residual).max() <= 1e-12 * np.abs(p).max()


def test_an_unstabilisable_system_is_a_work_error():
    from lnhd_cli.errors import WorkError

    with pytest.raises(WorkError, match="did not converge"):  # an unstable mode no input reaches
        numerics.solve_discrete_are(np.array([[2.0, 0], [0, 1]]), np.array([[0.0], [1.0]]),
                                    np.eye(2), [[1.0]])


def test_exp_sin_cos_are_the_c_librarys_elementwise():
    x = np.linspace(-20, 20, 101)
    assert numerics.exp(x).tolist() == [math.exp(v) for v in x]
    assert numerics.sin(x).tolist() == [math.sin(v) for v in x]
    assert numerics.cos(x.reshape(1, -1)).ravel().tolist() == [math.cos(v) for v in x]
    assert numerics.exp(np.array([800.0, -800.0, np.nan])).tolist()[:2] == [math.inf, 0.0]
    assert math.isnan(numerics.exp(np.array([np.nan]))[0]) and numerics.exp(1.0) == math.e


# ----------------------------------------------------------------------------- the sensor filter
def test_the_low_pass_keeps_a_constant_and_settles_on_a_step():
    assert zmp.low_pass([0.01] * 50, 60.0) == pytest.approx([0.01] * 50)
    step = zmp.low_pass([0.0] * 10 + [1.0] * 110, 60.0)
    assert step[:10] == [0.0] * 10 and step[-1] == pytest.approx(1.0, abs=1e-6)
    assert max(step) < 1.07  # a second-order Butterworth's overshoot (6 % at a sixth of the rate)
    # a single-tick spike of 2 cm reaches the filtered error as a fraction of itself
    spike = zmp.low_pass([0.0] * 30 + [0.02] + [0.0] * 29, 60.0)
    assert 0.002 < max(spike) < 0.01


def test_the_low_pass_holds_undefined_samples_and_refuses_a_cutoff_beyond_nyquist():
    held = zmp.low_pass([math.nan, 0.5, math.nan, math.nan, 0.5], 60.0)
    assert held == pytest.approx([0.5] * 5)  # at rest on the first defined sample
    assert all(math.isnan(v) for v in zmp.low_pass([math.nan] * 3, 60.0))
    with pytest.raises(ValueError, match=r"between 0 and half the rate \(30 Hz\)"):
        zmp.low_pass([0.0, 1.0], 60.0, cutoff=40.0)
