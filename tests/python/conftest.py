import signal

import numpy as np
import pytest

import flexgait as fg


@pytest.fixture(scope="session")
def model():
    return fg.make_model()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_state(rng, n=None):
    """States near walking postures (see tests/cpp/helpers.hpp)."""
    shape = (18,) if n is None else (n, 18)
    x = np.zeros(shape)
    x[..., 0] = 0.2 * rng.uniform(-1, 1, shape[:-1])
    x[..., 1] = 3.0 * rng.uniform(-1, 1, shape[:-1])
    x[..., 2] = 0.9 + 0.05 * rng.uniform(-1, 1, shape[:-1])
    for o in (0, 3):
        x[..., 3 + o] = 0.3 * rng.uniform(-1, 1, shape[:-1])
        x[..., 4 + o] = 0.5 + 0.5 * rng.uniform(-1, 1, shape[:-1])
        x[..., 5 + o] = 0.5 * rng.uniform(-1, 1, shape[:-1])
    x[..., 9:] = 2.0 * rng.uniform(-1, 1, shape[:-1] + (9,))
    return x


def contact_state(model, rng, extra=0.003):
    x = fg.standing_state(model)
    x[2] -= extra
    x[3:9] += 0.02 * rng.uniform(-1, 1, 6)
    x[9:] = 0.05 * rng.uniform(-1, 1, 9)
    return x


def default_sigint():
    """preexec_fn of a child that a test interrupts with SIGINT: a shell without job control
    starts background jobs with SIGINT ignored, which the child would inherit (Python then
    installs no KeyboardInterrupt handler), so the signal would not reach it."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
