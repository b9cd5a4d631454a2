"""Every execution backend gives the table of one local process, byte for byte."""

import pytest

from colourgym.bench import make_suite, map_units, rows_to_csv, run_suite, units
from colourgym.cli import main
from colourgym.utils import ColourGymError, ColourGymRuntimeError

# Two seeds x two regimes: four units, each of two oracles x one learner x two strategies.
GRID = dict(
    n_seeds=2, budget=5, n_pool=20, n_test=20, checkpoints=(5,), obs_mode="features",
    regimes=("noon", "dusk"), oracles=("person", "deutan"), learners=("spheres",),
)  # fmt: skip


TOML = """
[suite]
name = "quick"
n_seeds = 2
budget = 5
n_pool = 20
n_test = 20
checkpoints = [5]
obs_mode = "features"
regimes = ["noon", "dusk"]
oracles = ["person", "deutan"]
learners = ["spheres"]
"""


@pytest.fixture(scope="module")
def suite():
    return make_suite("quick", **GRID)


@pytest.fixture(scope="module")
def local(suite):
    return rows_to_csv(run_suite(suite, base_seed=11)[0])


@pytest.mark.slow  # a two-worker pool run; in CI
def test_local_workers_give_the_same_table(suite, local):
    assert rows_to_csv(run_suite(suite, base_seed=11, workers=2)[0]) == local


@pytest.mark.slow
def test_ray_gives_the_same_table(suite, local, socket_watch):
    import os

    ray = pytest.importorskip("ray")
    with socket_watch(os.getpid()) as watch:
        rows, _ = run_suite(suite, base_seed=11, backend="ray", workers=2)
    assert rows_to_csv(rows) == local
    # A local Ray listens on loopback only: its GCS, raylet, agents and workers.
    assert watch.seen and not watch.exposed()
    assert not ray.is_initialized()  # the local Ray it started is shut down


@pytest.mark.slow
def test_units_arrive_as_they_finish_and_each_once(suite):
    todo = units(suite, 11)
    seen = [unit for unit, _ in map_units(suite, todo, workers=2)]
    assert sorted(seen) == sorted(todo)


@pytest.mark.parametrize(
    "backend, address", [("dask", "tcp://127.0.0.1:1"), ("ray", "127.0.0.1:1")]
)
def test_an_unreachable_cluster_fails_clearly(suite, backend, address):
    pytest.importorskip("distributed" if backend == "dask" else "ray")
    with pytest.raises(ColourGymRuntimeError, match="cannot reach a scheduler at"):
        run_suite(suite, backend=backend, address=address)


def test_bad_backend_options_fail_clearly(suite):
    with pytest.raises(ColourGymError, match="valid backends: local, dask, ray"):
        run_suite(suite, backend="spark")
    with pytest.raises(ColourGymError, match="add --backend"):
        run_suite(suite, address="tcp://127.0.0.1:8786")
    with pytest.raises(ColourGymError, match="workers must be >= 0"):
        run_suite(suite, workers=-2)


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_table(suite, local, tmp_path, capsys, socket_watch):
    import os

    pytest.importorskip("distributed")
    # Through the command line: journaled as units finish (--out), then the final table.
    path = tmp_path / "grid.toml"
    path.write_text(TOML)
    argv = ["bench", "--suite", str(path), "--seed", "11", "--quiet", "--out", str(tmp_path),
            "--backend", "dask", "--workers", "2"]  # fmt: skip
    with socket_watch(os.getpid()) as watch:
        assert main(argv) == 0
    assert "(dask, 2 workers)" in capsys.readouterr().out
    # The scheduler and its workers listen on loopback only.
    assert watch.seen and not watch.exposed()
    assert (tmp_path / "curves.csv").read_text() == local
    assert main(["bench", "--backend", "dask", "--address", "tcp://127.0.0.1:1"]) == 1
    assert "cannot reach a scheduler" in capsys.readouterr().err


def test_dask_at_an_address_gives_the_same_table(suite, local):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp://",
        dashboard_address=None,
    ) as cluster:
        rows, _ = run_suite(suite, base_seed=11, backend="dask", address=cluster.scheduler_address)
    assert rows_to_csv(rows) == local
