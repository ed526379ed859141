"""The 3rd-order polynomial coefficients are the derivation's (``tools/derive3.py``, sympy).

Each family's coefficients are derived again from the profile's segments (exact integration,
the durations the solver computes from the final velocity and acceleration) and compared, as
expressions, with what the committed functions of ``core/order3/polynomials.py`` return when
called with sympy symbols: the expanded difference is 0 for every coefficient. A changed
coefficient in the module, or a changed family in the solver that the derivation mirrors,
fails here.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sy = pytest.importorskip("sympy")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
import derive3  # noqa: E402

from scurve_ptp.core.order3 import polynomials  # noqa: E402


def _exact(expr):
    """The committed expression with its float constants (1/2, 1/12, ...) made rational."""
    return sy.nsimplify(sy.sympify(expr), rational=True)


@pytest.mark.parametrize("name", sorted(derive3.FAMILIES))
def test_coefficients_are_the_derivation(name):
    family, args = derive3.FAMILIES[name]
    derived = family()
    committed = getattr(polynomials, name)(*args)
    assert len(derived) == len(committed)
    for k, (d, c) in enumerate(zip(derived, committed, strict=True)):
        assert sy.expand(d - _exact(c)) == 0, f"{name} coefficient {k}"


def test_udud_velocity_solution_is_the_derivation():
    s = derive3
    A, B = s.y_udud()
    committed = _exact(polynomials.y_udud_T(s.v0, s.a0, s.vf, s.af, s.J, s.T, s.x))
    assert sy.expand(sy.together(committed * A + B).as_numer_denom()[0]) == 0


def test_a_changed_coefficient_is_seen():
    family, args = derive3.FAMILIES["poly_acc0"]
    derived = family()
    committed = list(polynomials.poly_acc0(*args))
    committed[2] = committed[2] + args[0] * 1e-3  # one term off
    assert sy.expand(derived[2] - _exact(committed[2])) != 0
