"""No worker outlives the bench that started it, whatever ends the bench; nothing listens
beyond loopback."""

import json
import signal
import subprocess
import sys
import time

import pytest
from _wait import wait_until

from colourgym.bench._journal import PARTIAL, SUITE_FILE

psutil = pytest.importorskip("psutil")

# Many units of a few milliseconds each: the bench is still running when it is killed.
ARGV = [sys.executable, "-m", "colourgym.cli", "bench", "--seeds", "400", "--budget", "3",
        "--learners", "spheres", "--strategies", "random", "--obs-mode", "features",
        "--workers", "2", "--quiet"]  # fmt: skip


def _alive(pids):
    alive = []
    for pid in pids:
        try:
            if psutil.Process(pid).status() != psutil.STATUS_ZOMBIE:
                alive.append(pid)
        except psutil.NoSuchProcess:
            pass
    return alive


@pytest.mark.slow
def test_no_worker_outlives_a_killed_bench(tmp_path, socket_watch):
    # Two benches at once (their start-up is most of the time), one killed with SIGKILL and
    # one with SIGTERM, each once its workers run and a unit is on disk.
    signals = {"kill": signal.SIGKILL, "term": signal.SIGTERM}
    procs = {
        name: subprocess.Popen([*ARGV, "--out", str(tmp_path / name)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        for name in signals
    }  # fmt: skip
    watches = {name: socket_watch(proc.pid) for name, proc in procs.items()}
    errs = {}
    try:
        for watch in watches.values():
            watch.__enter__()
        pending = dict(procs)

        def signal_the_ready():
            for name, proc in list(pending.items()):
                journal = tmp_path / name / PARTIAL
                ready = journal.exists() and journal.stat().st_size
                assert proc.poll() is None, f"{name}: the bench ended before it was killed"
                if ready and len(watches[name].processes) >= 2:
                    time.sleep(0.3)  # one more look at its tree
                    proc.send_signal(signals[name])
                    del pending[name]
            return not pending

        wait_until(signal_the_ready, timeout=240, interval=0.05,
                   what=lambda: f"the benches to start: {', '.join(pending)} not yet")  # fmt: skip
        for name, proc in procs.items():
            errs[name] = proc.communicate(timeout=60)[1]
    finally:
        for watch in watches.values():
            watch.__exit__(None, None, None)
        for proc in procs.values():
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    for name, watch in watches.items():
        children = watch.processes
        assert len(children) >= 2, name  # the workers (and loky's resource tracker)
        wait_until(lambda pids=children: not _alive(pids), timeout=10, interval=0.1,
                   what=f"{name}: its workers {sorted(children)} to end")  # fmt: skip
        assert not watch.exposed(), name
        assert json.loads((tmp_path / name / SUITE_FILE).read_text()).get("finished") is None
        assert (tmp_path / name / PARTIAL).read_text().count("\n") >= 1
    # SIGTERM stops the bench as Ctrl-C does: one line, the journal kept for --resume.
    assert procs["term"].returncode == 130
    assert errs["term"].strip().splitlines()[-1].startswith("colourgym: interrupted")
    assert procs["kill"].returncode == -signal.SIGKILL
