"""The shared eigen-decomposition of the equivalent-system fits: core states, responses by
the modes against direct solves, and eigenvector components of the removed states."""

import numpy as np
import pytest

import symflight as sf
from symflight.analysis.hq.registry import stack_of
from symflight.analysis.hq.spectrum import Modes, core_states


@pytest.fixture(scope="module")
def f16():
    op = sf.trim(sf.build_model(sf.load_deck("aircraft/f16_sas.yaml")), V=153.0096, H=0.0)
    return stack_of([sf.linearize(op, outputs=["nz"])])


def _direct(A, b, c, d, omega):
    """c (jωI − A)⁻¹ b + d by numpy's solve, point by point, frequency by frequency."""
    n = A.shape[-1]
    return np.array(
        [
            [c[k] @ np.linalg.solve(1j * w * np.eye(n) - A[k], b[k]) + d[k] for w in omega]
            for k in range(A.shape[0])
        ]
    )


def test_core_states_drop_the_downstream_integrators(f16):
    keep = core_states(f16.A)
    dropped = sorted(set(f16.state_names) - {f16.state_names[k] for k in keep})
    assert dropped == ["psi", "x", "y"]  # x and y first, then psi (it acted on them only)


def test_core_states_keep_a_state_that_acts_only_on_itself():
    A = np.array([[[-1.0, 0.0], [1.0, -2.0]]])  # state 1 acts on nothing else but decays
    assert core_states(A).tolist() == [0, 1]
    A = np.array([[[-1.0, 0.0], [1.0, 0.0]]])  # state 1: a pure integrator of state 0
    assert core_states(A).tolist() == [0]


def test_responses_by_the_modes_equal_direct_solves(f16):
    omega = np.logspace(-1, 1, 7)
    modes = Modes(f16.A, f16.state_names)
    j = f16.input_names.index("elevator")
    for out in ("q", "nz", "beta"):
        i = f16.output_names.index(out)
        b, c, d = f16.B[:, :, j], f16.C[:, i, :], f16.D[:, i, j]
        G = modes.response(b, c, d, omega)
        ref = _direct(f16.A, b, c, d, omega)
        np.testing.assert_allclose(G, ref, rtol=1e-11, atol=1e-14 * np.abs(ref).max())


def test_an_output_of_a_removed_state_and_a_defective_basis_are_solved():
    # c reads x (removed): the response is solved, not taken from the core's modes
    A = np.array([[[-1.0, 0.0], [1.0, 0.0]]])
    b, c, d = np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]]), np.zeros(1)
    omega = np.array([0.5, 2.0])
    modes = Modes(A, ("u", "x"))
    np.testing.assert_allclose(
        modes.response(b, c, d, omega), _direct(A, b, c, d, omega), rtol=1e-14
    )
    # a Jordan block (s + 1)^-2 with a perturbation of 1e-14: its eigenbasis is
    # ill-conditioned, the residues cancel; the points are solved
    J = np.array([[[-1.0, 1.0], [1e-14, -1.0]], [[-1.0, 1.0], [0.0, -2.0]]])
    b, c, d = np.array([[0.0, 1.0]] * 2), np.array([[1.0, 0.0]] * 2), np.zeros(2)
    G = Modes(J, ("a", "b")).response(b, c, d, omega)
    np.testing.assert_allclose(G, _direct(J, b, c, d, omega), rtol=1e-13)


def test_a_removed_states_eigenvector_component_follows_the_core():
    # phi' = 0.6 beta (phi acts on nothing): its component of the Dutch-roll vector is
    # 0.6 v_beta / lambda, as the full matrix's eigenvector has it
    zeta, w = 0.05, 1.2
    A = np.array([[[0.0, -1.0, 0.0], [w**2, -2 * zeta * w, 0.0], [0.6, 0.0, 0.0]]])
    modes = Modes(A, ("beta", "r", "phi"))
    assert modes.names == ("beta", "r")
    _, _, index = modes.pair(("beta", "r"))
    v = modes.vector(index)[0]
    lam, V = np.linalg.eig(A[0])
    k = np.argmin(np.abs(lam - modes.lam[0, index[0]]))
    full = V[:, k] / V[0, k]
    np.testing.assert_allclose(v / v[0], full, rtol=1e-12)
    assert modes.ratio(index, "phi", "beta")[0] == pytest.approx(0.6 / w, rel=1e-12)
