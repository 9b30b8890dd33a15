"""The thread-pool policy: defaults, the user's environment variables and explicit counts winning,
bad counts rejected, and ``limited`` restoring the pools it changed."""
import numba
import pytest
from threadpoolctl import threadpool_info

from aeroelastic_components.common import thread_pools as tp


def test_defaults_one_blas_thread_and_numba_by_size():
    small = tp.choose(tp.NUMBA_PARALLEL_MIN_BOXES - 1, env={})
    large = tp.choose(tp.NUMBA_PARALLEL_MIN_BOXES, env={})
    assert small == tp.ThreadPolicy(blas=1, numba=1)
    assert large == tp.ThreadPolicy(blas=1, numba=numba.config.NUMBA_NUM_THREADS)


@pytest.mark.parametrize("name", tp.BLAS_ENV)
def test_user_blas_variable_leaves_blas_alone(name):
    assert tp.choose(10, env={name: "2"}).blas is None
    assert tp.choose(10, env={name: "2"}).numba == 1


def test_user_numba_variable_leaves_numba_alone():
    p = tp.choose(5000, env={"NUMBA_NUM_THREADS": "1"})
    assert p == tp.ThreadPolicy(blas=1, numba=None)


def test_explicit_counts_win_over_environment():
    env = {"OPENBLAS_NUM_THREADS": "4", "NUMBA_NUM_THREADS": "4"}
    assert tp.choose(10, blas=2, numba=1, env=env) == tp.ThreadPolicy(blas=2, numba=1)


@pytest.mark.parametrize("kw", [dict(blas=0), dict(numba=-1), dict(blas=1.5), dict(numba=True)])
def test_bad_counts_name_the_input(kw):
    name = "blas_threads" if "blas" in kw else "numba_threads"
    with pytest.raises(ValueError, match=name + r" must be an integer in \[1, 1024\]"):
        tp.choose(10, env={}, **kw)


def test_bad_box_count():
    with pytest.raises(ValueError, match="n_boxes"):
        tp.choose(-1, env={})


def _blas_counts():
    return [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]


def test_limited_sets_and_restores():
    import numpy  # noqa: F401  (loads numpy's BLAS)
    import scipy.linalg  # noqa: F401  (and scipy's own copy)
    before_blas, before_numba = _blas_counts(), numba.get_num_threads()
    assert before_blas, "no BLAS library found by threadpoolctl"
    with tp.limited(tp.ThreadPolicy(blas=1, numba=1)):
        assert set(_blas_counts()) == {1}
        assert numba.get_num_threads() == 1
    assert _blas_counts() == before_blas
    assert numba.get_num_threads() == before_numba


def test_limited_none_leaves_pools():
    before_blas, before_numba = _blas_counts(), numba.get_num_threads()
    with tp.limited(tp.ThreadPolicy(blas=None, numba=None)):
        assert _blas_counts() == before_blas
        assert numba.get_num_threads() == before_numba


def test_build_problem_rejects_bad_threads():
    from aeroelastic_components.coupling.static_model import _thread_policy
    with pytest.raises(ValueError, match="threads must be 'auto'"):
        _thread_policy(2, None)


def _small_model():
    from aeroelastic_components.app.model_file import parse_model
    return parse_model({"wing": {"semi_span": 5.0, "root_chord": 1.0, "tip_chord": 1.0, "chordwise_boxes": 2,
                                 "spanwise_boxes": 6},
                        "structure": {"elements": {"wing": 6}}, "flight": {"q": 1000.0, "alpha_deg": 2.0}})


def test_box_count_is_the_lattice_count():
    from aeroelastic_components.coupling.static_model import ModelDefinition
    from aeroelastic_components.app.model_file import load_model
    from aeroelastic_components.app.paper_cases import MODELS_DIR
    for d in (ModelDefinition.from_model(_small_model()),
              ModelDefinition.from_model(load_model(MODELS_DIR / "atr72_wingbox.toml"))):
        assert d.n_boxes == d.folding_wing().aero_layout.n_boxes


def test_run_static_holds_the_policy_and_restores_the_pools():
    from aeroelastic_components.app.analysis import run_static
    before_blas, before_numba = _blas_counts(), numba.get_num_threads()
    r = run_static(_small_model(), blas_threads=1, numba_threads=1)
    assert r["converged"]
    assert (r["blas_threads"], r["numba_threads"]) == (1, 1)
    assert _blas_counts() == before_blas
    assert numba.get_num_threads() == before_numba
