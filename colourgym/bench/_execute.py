"""Where a suite's units run: local processes (joblib), a dask cluster or a Ray cluster.

One mechanism for all three: :func:`map_units` hands :func:`~colourgym.bench._runner.run_unit`
and one unit to each task and yields ``(unit, rows)`` as tasks finish. A unit's rows depend on
the suite and the unit alone (its seed streams, one BLAS thread), so every backend and every
worker count gives the same rows; the caller puts them in the suite's order.
"""

from __future__ import annotations

import contextlib
import os
import socket
import threading
import warnings
from collections.abc import Iterator, Sequence
from urllib.parse import urlsplit

from colourgym.bench._runner import Unit, run_unit
from colourgym.bench._suites import Suite
from colourgym.utils._errors import ColourGymError, ColourGymRuntimeError, require

#: Execution backends, by name.
BACKENDS = ("local", "dask", "ray")

#: Seconds to wait for a cluster's scheduler to answer.
CONNECT_TIMEOUT = 10.0


#: Seconds between a worker's checks that the bench that started it is alive.
WATCH_INTERVAL = 0.25

#: Loopback: where local clusters listen, and nowhere else.
LOOPBACK = "127.0.0.1"

_watched: set[int] = set()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - a process of another user took the PID
        return False
    return True


def guard_worker(bench_pid: int) -> None:
    """In a worker process: exit as soon as the bench process ``bench_pid`` is gone.

    A daemon thread checks every :data:`WATCH_INTERVAL` seconds that the worker's parent is
    still the one it started with and that ``bench_pid`` is alive; when not (the bench was
    killed, by any signal), the worker exits at once. Does nothing in the bench itself, and
    starts one thread per process however often it is called.
    """
    pid = os.getpid()
    if pid == bench_pid or pid in _watched:
        return
    _watched.add(pid)
    parent = os.getppid()

    def watch() -> None:
        import time

        while os.getppid() == parent and _alive(bench_pid):
            time.sleep(WATCH_INTERVAL)
        os._exit(1)

    threading.Thread(target=watch, name="colourgym-watchdog", daemon=True).start()


def _task(
    suite: Suite, unit: Unit, bench_pid: int | None = None, plugins: dict | None = None
) -> tuple[Unit, list[dict]]:
    if bench_pid is not None:
        guard_worker(bench_pid)
    if plugins:  # what the user registered in the bench's process
        from colourgym.bench._plugins import install_plugins

        install_plugins(plugins)
    return unit, run_unit(suite, unit)


def resolve_workers(workers: int | None) -> int:
    """Worker processes for ``workers``: ``0`` or ``None`` is one per core this process may use."""
    if workers is None or workers == 0:
        if hasattr(os, "sched_getaffinity"):
            return len(os.sched_getaffinity(0)) or 1
        return os.cpu_count() or 1
    if workers < 0:
        raise ColourGymError(f"workers must be >= 0 (0: one per core), got {workers}")
    return int(workers)


def check_backend(backend: str, address: str | None = None) -> None:
    """Fail on an unknown backend, or an address given to the local one."""
    if backend not in BACKENDS:
        raise ColourGymError(f"unknown backend {backend!r}; valid backends: {', '.join(BACKENDS)}")
    if address is not None and backend == "local":
        raise ColourGymError("--address is the address of a dask or Ray cluster: add --backend")


def map_units(
    suite: Suite,
    units: Sequence[Unit],
    *,
    backend: str = "local",
    workers: int | None = 1,
    address: str | None = None,
) -> Iterator[tuple[Unit, list[dict]]]:
    """Run ``units`` of ``suite``; yield ``(unit, rows)`` as each finishes, in any order.

    Parameters
    ----------
    suite
        The suite.
    units
        Its units to run.
    backend
        ``"local"``: joblib processes on this machine (one worker runs in this process);
        ``"dask"``: a dask.distributed scheduler at ``address``, or a LocalCluster of
        ``workers`` processes; ``"ray"``: a Ray cluster at ``address``, or a local Ray of
        ``workers`` CPUs.
    workers
        Processes (CPUs for Ray) when the backend starts them; ``0`` for one per core.
    address
        A running cluster's address (``tcp://host:8786`` for dask; ``host:6379``,
        ``ray://host:10001`` or ``auto`` for Ray).
    """
    check_backend(backend, address)
    units = list(units)
    if not units:
        return
    n = resolve_workers(workers)
    from colourgym.bench._plugins import user_plugins

    plugins = user_plugins()  # users' registrations, for the workers
    if backend == "local":
        yield from _local(suite, units, n, plugins)
    elif backend == "dask":
        yield from _dask(suite, units, n, address, plugins)
    else:
        yield from _ray(suite, units, n, address, plugins)


def _local(suite, units, n, plugins=None):
    if n == 1 or len(units) == 1:
        for unit in units:
            yield _task(suite, unit)
        return
    from joblib import Parallel, delayed, parallel_config

    pid = os.getpid()
    # Each worker watches this process from its start, so none outlives a killed bench.
    with parallel_config(backend="loky", initializer=guard_worker, initargs=(pid,)):
        parallel = Parallel(n_jobs=min(n, len(units)), return_as="generator_unordered")
    with warnings.catch_warnings():
        # Stopping early (an interrupted sweep) cancels the tasks in flight, as it should.
        warnings.filterwarnings("ignore", message=".*tasks which were still being processed")
        yield from parallel(delayed(_task)(suite, unit, pid, plugins) for unit in units)


def check_reachable(address: str, default_port: int) -> None:
    """Fail with a clear message when nothing listens at ``address`` (``host:port``)."""
    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme not in ("tcp", "tls", "ray"):
        return  # in-process and other transports: their client says what is wrong
    try:
        host, port = parts.hostname, parts.port or default_port
    except ValueError:
        raise ColourGymError(f"bad cluster address {address!r}; expected host:port") from None
    if not host:
        raise ColourGymError(f"bad cluster address {address!r}; expected host:port")
    try:
        socket.create_connection((host, port), timeout=CONNECT_TIMEOUT).close()
    except OSError as exc:
        raise ColourGymRuntimeError(f"cannot reach a scheduler at {address!r}: {exc}") from None


def _dask(suite, units, n, address, plugins=None):
    require("distributed", "colourgym[cluster]")
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        # On loopback only, no dashboards; each worker watches this process.
        cluster = LocalCluster(
            n_workers=n, threads_per_worker=1, processes=True, host=LOOPBACK,
            dashboard_address=None, worker_dashboard_address=None,
        )  # fmt: skip
        client = Client(cluster)
        client.run(guard_worker, os.getpid())
    else:
        check_reachable(address, 8786)
        try:
            client = Client(address, timeout=CONNECT_TIMEOUT)
        except OSError as exc:
            raise ColourGymRuntimeError(
                f"cannot reach a dask scheduler at {address!r}: {exc}"
            ) from None
    futures = []
    try:
        pid = os.getpid() if cluster is not None else None
        futures = [client.submit(_task, suite, unit, pid, plugins, pure=False) for unit in units]
        for future in as_completed(futures):
            yield future.result()
    finally:
        if futures:
            client.cancel(futures)
        client.close()
        if cluster is not None:
            cluster.close()


@contextlib.contextmanager
def _loopback_ray() -> Iterator[None]:
    # Ray takes this machine's network address as the node's unless clusters are off (as on
    # macOS and Windows); off, the node is 127.0.0.1 and every server it starts listens
    # there. Only while a local Ray starts: a later connection to a cluster is not changed.
    import sys

    name, flag = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "ENABLE_RAY_CLUSTER"
    env = os.environ.get(name)
    os.environ[name] = "0"
    constants = sys.modules.get("ray._private.ray_constants")
    old = getattr(constants, flag, None)
    if constants is not None:  # imported already: the flag was read then
        setattr(constants, flag, False)
    try:
        yield
    finally:
        if env is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = env
        constants = sys.modules.get("ray._private.ray_constants")
        if constants is not None:
            setattr(constants, flag, True if old is None else old)


def _ray(suite, units, n, address, plugins=None):
    ray = require("ray", "colourgym[cluster]")

    started = False
    if not ray.is_initialized():
        if address is not None and address != "auto":
            check_reachable(address.removeprefix("ray://"), 6379)
        options = {"include_dashboard": False, "log_to_driver": False,
                   "configure_logging": False}  # fmt: skip
        if address is None:
            # A local Ray on loopback only: its node address, and so every port it opens.
            options.update(num_cpus=n, _node_ip_address=LOOPBACK)
        try:
            if address is None:
                with _loopback_ray():
                    ray.init(address=address, **options)
            else:
                ray.init(address=address, **options)
        except ConnectionError as exc:
            raise ColourGymRuntimeError(
                f"cannot reach a Ray cluster at {address!r}: {exc}"
            ) from None
        started = True
    task = ray.remote(num_cpus=1)(_task)
    pending = []
    try:
        suite_ref = ray.put(suite)
        pid = os.getpid() if started and address is None else None
        pending = [task.remote(suite_ref, unit, pid, plugins) for unit in units]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield ray.get(ref)
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
