"""The Ray engine: the same runs as Ray tasks, on a local Ray bound to loopback or on an existing cluster.

Ray is an optional extra (`pip install rigbench[ray]`); it is imported only when this engine runs. A task runs into
a temporary folder on whatever node it lands on and returns the files of its run folder; the driver writes them
under DIR, so a multi-node cluster needs no shared file system. Tasks are plain functions (no runtime_env): each
sets MUJOCO_GL itself, before it imports the simulator.

A Ray cluster runs whatever code its clients send: an open Ray head is remote code execution for anyone who
reaches its ports. So an `address` that is not this machine's loopback is refused unless the caller says the
cluster is trusted (`trusted_cluster=True`, the CLI's --trusted-cluster): token authentication on, its ports
firewalled to the machines that should use it (README, "Running a suite on a Ray cluster").
"""

from __future__ import annotations

import dataclasses
import ipaddress
import os
import secrets
import signal
import threading
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from rigbench.scenarios.atomic import write_bytes
from rigbench.scenarios.batch.engines import OnResult, record_error, run_dir
from rigbench.scenarios.batch.plan import PlannedRun
from rigbench.scenarios.batch.contract import METRICS_FILE
from rigbench.scenarios.batch.task import execute_run, prepare_worker

OBJECT_STORE_BYTES = 200 * 1024**2  # the default is ~30 % of RAM; run folders are kilobytes to a few MB


class RayUnavailableError(RuntimeError):
    """Ray is not installed, a local Ray could not be kept on loopback, or a cluster address off this machine was
    given without saying the cluster is trusted. The CLI maps it to exit code 2."""


def is_loopback_address(address: str) -> bool:
    """Whether a Ray address (`host:port`, `ray://host:port`, `[v6]:port`) names this machine's loopback.

    Only `localhost` and literal loopback IPs (127.0.0.0/8, ::1) count; another host name is not resolved (what it
    resolves to may change), and `auto` (RAY_ADDRESS, or whatever cluster runs here) is not loopback.
    """
    text = address.strip()
    if "://" in text:
        text = text.split("://", 1)[1]
    text = text.split("/", 1)[0]
    if text.startswith("["):
        host = text[1:text.find("]")] if "]" in text else ""
    elif text.count(":") == 1:
        host = text.split(":", 1)[0]
    else:
        host = text  # a bare host, or a bare IPv6 address
    if host.lower().rstrip(".") == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check_address(address: str | None, *, trusted_cluster: bool) -> None:
    """Refuse a cluster address off this machine unless the cluster is trusted. Raises RayUnavailableError."""
    if address is None or trusted_cluster or is_loopback_address(address):
        return
    what = ("--address auto connects to whatever cluster RAY_ADDRESS or this machine's `ray start` names"
            if address.strip() == "auto" else f"--address {address!r} is not this machine's loopback")
    raise RayUnavailableError(
        f"{what}. A Ray cluster runs any code a client sends it: "
        "connect only to a cluster that is yours, has token authentication on (RAY_AUTH_MODE=token) and whose ports "
        "are firewalled to your machines, and then say so with --trusted-cluster (README, \"Running a suite on a "
        "Ray cluster\")")


def _ray_task(run: PlannedRun, scenario_text: str | None) -> tuple[dict[str, Any], dict[str, bytes]]:
    """Runs on a Ray worker: the run into a scratch folder; returns its metrics document and its files.

    A scenario given as a file travels as text: on another node of a cluster the driver's path does not exist.
    """
    prepare_worker(render_threads=1)  # Ray gives each task one CPU
    with tempfile.TemporaryDirectory(prefix="rigbench-run-") as scratch:
        out = Path(scratch) / "run"
        if scenario_text is not None and not Path(run.source).is_file():
            source = Path(scratch) / Path(run.source).name
            source.write_text(scenario_text)
            run = dataclasses.replace(run, source=str(source))
        doc = execute_run(run, out)
        files = {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
                 if p.is_file() and not p.name.startswith(".")}
    return doc, files


def _scenario_text(run: PlannedRun) -> str | None:
    path = Path(run.source)
    if path.suffix not in (".yaml", ".yml"):
        return None  # a scenario name: every node has the suites of its own rigbench install
    try:
        return path.read_text()
    except OSError:
        return None  # the worker records the loader's error


def _write_run_files(directory: Path, files: dict[str, bytes]) -> None:
    # metrics.json last: its presence is what `--resume` takes as "this run is done".
    for name in sorted(files, key=lambda n: n == METRICS_FILE):
        write_bytes(directory / name, files[name])


@contextmanager
def _env(values: dict[str, str]) -> Iterator[None]:
    """Set environment variables that are not set yet, and restore them afterwards."""
    added = {k: v for k, v in values.items() if k not in os.environ}
    os.environ.update(added)
    try:
        yield
    finally:
        for k in added:
            os.environ.pop(k, None)


@contextmanager
def ray_session(*, workers: int, address: str | None) -> Iterator[Any]:
    """ray, initialised: a fresh local Ray on 127.0.0.1 (address None) or a connection to a cluster; shut down after.

    Local Ray binds the host's public interface unless it is told not to. In Ray 2.60 `_node_ip_address=
    "127.0.0.1"` is ignored on Linux (it is resolved back to the public address); what keeps every server on
    loopback is RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0 (Ray's "no cluster" mode, the default on macOS and Windows);
    the node address is checked after start. Token authentication stays on, with a token held in the environment
    rather than written to ~/.ray/auth_token.
    """
    local = address is None
    env = {"RAY_USAGE_STATS_ENABLED": "0"}
    if local:
        env.update({"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_AUTH_MODE": "token",
                    "RAY_AUTH_TOKEN": secrets.token_hex(32)})
    temp_dir = tempfile.mkdtemp(prefix="rbray-", dir="/tmp") if local else None  # short: Ray's socket paths
    imported_before = "ray" in sys.modules
    try:
        # ray.init(address=None) connects to RAY_ADDRESS when it is set: the private Ray must not become a cluster
        # someone else chose. The variable is hidden while the private Ray runs, and restored after.
        with _env(env), _without_env("RAY_ADDRESS" if local else None), _keep_sigterm_handler() as restore_sigterm:
            try:
                import ray
            except ModuleNotFoundError as exc:
                raise RayUnavailableError("the ray engine needs Ray: pip install 'rigbench[ray]' "
                                          "(or `make setup`, which installs it)") from exc
            if local:
                from ray._private import ray_constants

                # Ray reads these variables when it is first imported; where something imported it before, the
                # driver's copies are refreshed too (Ray's own processes read the environment they inherit).
                was_cluster, ray_constants.ENABLE_RAY_CLUSTER = ray_constants.ENABLE_RAY_CLUSTER, False
                if imported_before:
                    _refresh_auth_config()
                try:
                    ray.init(address=None, num_cpus=workers, include_dashboard=False, _temp_dir=temp_dir,
                             object_store_memory=OBJECT_STORE_BYTES, log_to_driver=False, configure_logging=False)
                    restore_sigterm()
                    node_ips = {n["NodeManagerAddress"] for n in ray.nodes()}
                    if node_ips != {"127.0.0.1"}:
                        ray.shutdown()
                        raise RayUnavailableError(f"local Ray is not on loopback (node address {node_ips})")
                    try:
                        yield ray
                    finally:
                        ray.shutdown()
                finally:
                    ray_constants.ENABLE_RAY_CLUSTER = was_cluster
            else:
                ray.init(address=address, log_to_driver=False, configure_logging=False)
                restore_sigterm()
                try:
                    yield ray
                finally:
                    ray.shutdown()
    finally:
        if temp_dir is not None:
            shutil.rmtree(temp_dir, ignore_errors=True)


@contextmanager
def _without_env(name: str | None) -> Iterator[None]:
    saved = os.environ.pop(name, None) if name else None
    try:
        yield
    finally:
        if saved is not None:
            os.environ[name] = saved


@contextmanager
def _keep_sigterm_handler() -> Iterator[Callable[[], None]]:
    """ray.init installs its own SIGTERM handler (sys.exit): the function yielded puts the batch's back (for a
    batch SIGTERM is Ctrl-C: stop, write what finished); it is put back at the end as well."""
    main = threading.current_thread() is threading.main_thread()
    previous = signal.getsignal(signal.SIGTERM) if main else None

    def restore() -> None:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)

    try:
        yield restore
    finally:
        restore()


def _refresh_auth_config() -> None:
    """Make an already-imported Ray see RAY_AUTH_MODE / RAY_AUTH_TOKEN (it caches both), as ray.init does itself."""
    from ray._raylet import AuthenticationTokenLoader, Config

    Config.initialize("")
    AuthenticationTokenLoader.instance().reset_cache()


class RayEngine:
    """At most `workers` runs in flight; a run past `timeout_s` (counted from submission) is cancelled by force."""

    def __init__(self, *, workers: int, timeout_s: float | None = None, address: str | None = None,
                 trusted_cluster: bool = False) -> None:
        """trusted_cluster: allow an `address` that is not this machine's loopback (check_address)."""
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        check_address(address, trusted_cluster=trusted_cluster)
        self.workers, self.timeout_s, self.address = workers, timeout_s, address

    def execute(self, runs: Sequence[PlannedRun], out_dir: Path, on_result: OnResult) -> None:
        if not runs:
            return
        with ray_session(workers=self.workers, address=self.address) as ray:
            remote = ray.remote(num_cpus=1, max_retries=0)(_ray_task)
            pending = list(runs)
            in_flight: dict[Any, tuple[PlannedRun, float]] = {}
            try:
                while pending or in_flight:
                    while pending and len(in_flight) < self.workers:
                        run = pending.pop(0)
                        in_flight[remote.remote(run, _scenario_text(run))] = (run, time.monotonic())
                    timeout = None
                    if self.timeout_s is not None:
                        first = min(t for _, t in in_flight.values())
                        timeout = max(0.0, first + self.timeout_s - time.monotonic()) + 0.01
                    done, _ = ray.wait(list(in_flight), num_returns=1, timeout=timeout)
                    for ref in done:
                        run, started = in_flight.pop(ref)
                        on_result(run, self._collect(ray, ref, run, out_dir, time.monotonic() - started))
                    now = time.monotonic()
                    for ref, (run, started) in list(in_flight.items()):
                        if self.timeout_s is not None and now - started > self.timeout_s:
                            ray.cancel(ref, force=True)  # kills the worker process that runs it
                            del in_flight[ref]
                            on_result(run, record_error(out_dir, run, f"timeout after {self.timeout_s:g} s", None,
                                                        wall_s=now - started))
            finally:
                for ref in in_flight:
                    ray.cancel(ref, force=True)

    @staticmethod
    def _collect(ray: Any, ref: Any, run: PlannedRun, out_dir: Path, elapsed_s: float) -> dict[str, Any]:
        try:
            doc, files = ray.get(ref)
        except Exception as exc:  # noqa: BLE001 - a worker that died (RayTaskError, WorkerCrashedError, ...)
            return record_error(out_dir, run, f"ray task failed: {type(exc).__name__}: {exc}"[:2000], None,
                                wall_s=elapsed_s)
        _write_run_files(run_dir(out_dir, run), files)
        return doc
