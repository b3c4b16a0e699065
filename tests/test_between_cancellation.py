"""``between`` and ``minus`` of nearby poses far from the origin (relative poses
in a large map): the translations are subtracted before they are rotated, so
the result is accurate relative to the *difference*, not to the size of the
translations (inverse-then-compose loses ~9 digits here). Reference: mpmath."""

import mpmath
import numpy as np
import pytest

from liekit import SE2, SE3, SO2, SO3

EPS = np.finfo(np.float64).eps


def _pairs(cls, rot, n=40, seed=5):
    rng = np.random.default_rng(seed)
    d = cls.point_dim
    x = cls.from_rotation_translation(rot.random(n, rng=rng), 1e6 * rng.normal(size=(n, d)))
    y = cls.from_rotation_translation(
        rot.random(n, rng=rng), x.translation() + 1e-3 * rng.normal(size=(n, d))
    )
    return x, y


@pytest.mark.parametrize("cls, rot", [(SE2, SO2), (SE3, SO3)])
def test_between_translation_is_accurate_relative_to_the_difference(cls, rot):
    x, y = _pairs(cls, rot)
    z = x.between(y)
    with mpmath.workdps(40):
        worst = 0.0
        for i in range(x.shape[0]):
            r = mpmath.matrix(x[i].rotation().as_matrix().tolist())
            d = mpmath.matrix(y.translation()[i].tolist()) - mpmath.matrix(
                x.translation()[i].tolist()
            )
            exact = r.T * d
            got = mpmath.matrix(z.translation()[i].tolist())
            worst = max(worst, float(mpmath.norm(got - exact) / mpmath.norm(exact)))
    assert worst < 8 * EPS, worst / EPS


@pytest.mark.parametrize("cls, rot", [(SE2, SO2), (SE3, SO3)])
def test_minus_of_nearby_far_poses_round_trips(cls, rot):
    x, y = _pairs(cls, rot)
    for side in ("right", "left"):
        tau = x.minus(y, side=side)
        back = y.plus(tau, side=side)
        # the round trip is limited by the size of the translations (1e6), not
        # by the cancellation in x - y
        err = np.abs(back.translation() - x.translation()).max()
        assert err < 64 * EPS * 1e6, (side, err)
        # right minus is Log(y⁻¹ x): its Exp is the relative motion y.between(x)
        if side == "right":
            np.testing.assert_allclose(
                cls.exp(tau).translation(), y.between(x).translation(), rtol=1e-12, atol=1e-15
            )
