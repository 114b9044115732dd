"""Where the heavy jobs of ``evaluate``, ``stability`` and ``reference`` run.

    runner = open_runner(args.scheduler)          # None: in this process
    with runner:
        bands = runner.map(bake_band_task, calls, desc="reference tiles", progress=True)

:class:`InProcess` calls the task functions one after another here: what the
commands did before Dask, with no Dask installed. :class:`DaskRunner` submits
them to a running Dask scheduler (``--scheduler ADDRESS``, or the usual
``DASK_SCHEDULER_ADDRESS``): the client only ships the tasks' arguments and
gathers their results by value, so the workers need the package installed
and nothing else shared (no file system, no cache).

Faults: each task may be retried (``retries``), and the scheduler re-runs a
task whose worker died (up to its ``allowed-failures``, 3 by default). A
result is gathered as soon as its task finishes and the future released, so
a worker that dies later takes nothing finished with it; ``on_done`` lets the
caller put each result in its cache at once (a run that is itself killed
resumes from there).

Results are returned in the order of ``calls``, whatever order they finish
in, so everything computed from them is the same as in-process.
"""
from __future__ import annotations

import os
import uuid
from typing import Any, Callable, Sequence

from compositor.errors import CompositorError, UsageError
from compositor.eval.progress import Progress

#: The environment variable Dask's own clients read for the scheduler's address.
SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
#: Times a task that raised is retried before the run fails (a dead worker
#: does not count: the scheduler reschedules its tasks on its own).
DEFAULT_RETRIES = 2
#: Seconds to wait for the scheduler when connecting.
CONNECT_TIMEOUT = 30.0

OnDone = Callable[[int, Any], None]


def _value(value: Any) -> Any:
    return value


def scheduler_address(option: str | None = None) -> str | None:
    """The scheduler to use: ``--scheduler``, else ``$DASK_SCHEDULER_ADDRESS``, else None."""
    address = option if option else os.environ.get(SCHEDULER_ENV, "")
    return address.strip() or None


def import_distributed() -> Any:
    """The ``distributed`` module. Without the ``dask`` extra this raises the
    ModuleNotFoundError, which the CLI turns into its one line naming the
    extra (:mod:`compositor.extras`)."""
    import distributed

    return distributed


class InProcess:
    """Runs every task here, in order (no Dask needed)."""

    distributed = False

    def __enter__(self) -> "InProcess":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        pass

    def describe(self) -> str:
        return "in-process"

    def scatter(self, value: Any) -> Any:
        return value

    def host_threads(self) -> dict[str, int]:
        return {}

    def map(self, fn: Callable[..., Any], calls: Sequence[tuple], *, desc: str,
            progress: bool | None = False, on_done: OnDone | None = None) -> list[Any]:
        out = []
        with Progress(len(calls), desc, unit="tasks", enabled=progress) as bar:
            for i, args in enumerate(calls):
                result = fn(*args)
                if on_done is not None:
                    on_done(i, result)
                out.append(result)
                bar.update(1)
        return out


class DaskRunner:
    """Runs tasks on a Dask cluster through a ``distributed.Client``."""

    distributed = True

    def __init__(self, client: Any, retries: int = DEFAULT_RETRIES, own: bool = False) -> None:
        self.client = client
        self.retries = int(retries)
        self._own = own

    @classmethod
    def connect(cls, address: str, retries: int = DEFAULT_RETRIES,
                timeout: float = CONNECT_TIMEOUT) -> "DaskRunner":
        """A client of the scheduler at ``address`` (closed with the runner)."""
        distributed = import_distributed()
        try:
            client = distributed.Client(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise UsageError(f"cannot reach the Dask scheduler at '{address}': {exc}") from None
        except ValueError as exc:
            raise UsageError(f"--scheduler {address}: {exc}") from None
        return cls(client, retries, own=True)

    def __enter__(self) -> "DaskRunner":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        if self._own:
            self.client.close()
            self._own = False

    def describe(self) -> str:
        workers = self.client.scheduler_info().get("workers", {})
        return f"Dask scheduler {self.client.scheduler.address}, {len(workers)} workers"

    def host_threads(self) -> dict[str, int]:
        """Task threads of all the workers on each host: how many tasks may run
        on one machine at once (a task that spawns threads of its own gives
        each its share of the machine's cores, :func:`task_threads`)."""
        share: dict[str, int] = {}
        for w in self.client.scheduler_info().get("workers", {}).values():
            host = str(w.get("host", ""))
            share[host] = share.get(host, 0) + max(1, int(w.get("nthreads", 1)))
        return share

    def scatter(self, value: Any) -> Any:
        """Send ``value`` to the cluster once; tasks given the returned future
        receive the value itself (a scene is shipped once, not per task).

        Not ``Client.scatter``: scattered data lives only on the workers, and
        when the worker holding it dies, every task needing it is cancelled.
        A task returning the value keeps it in the scheduler's graph, which
        runs it again wherever the value is lost.
        """
        return self.client.submit(_value, value, key=f"value-{uuid.uuid4().hex}", pure=False)

    def map(self, fn: Callable[..., Any], calls: Sequence[tuple], *, desc: str,
            progress: bool | None = False, on_done: OnDone | None = None) -> list[Any]:
        distributed = import_distributed()
        token = uuid.uuid4().hex[:10]
        name = getattr(fn, "__name__", "task")
        futures = [self.client.submit(fn, *args, key=f"{name}-{token}-{i}", pure=False,
                                      retries=self.retries)
                   for i, args in enumerate(calls)]
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[Any] = [None] * len(futures)
        try:
            with Progress(len(futures), desc, unit="tasks", enabled=progress) as bar:
                for fut in distributed.as_completed(futures, loop=self.client.loop):
                    i = index[fut.key]
                    try:
                        result = fut.result()
                    except distributed.scheduler.KilledWorker as exc:
                        raise CompositorError(
                            f"{desc}: task {i} killed every worker it ran on ({exc}); "
                            f"it is not retried further") from None
                    fut.release()
                    results[i] = result
                    if on_done is not None:
                        on_done(i, result)
                    bar.update(1)
        except BaseException:
            self.client.cancel([f for f in futures if not f.done()])
            raise
        return results


#: What runs an evaluation's tasks: this process, or a Dask cluster.
Runner = InProcess | DaskRunner


def task_threads(share: dict[str, int]) -> int | None:
    """Threads for a task on this worker: the machine's cores over the task
    threads of every worker on it (``share``, :meth:`DaskRunner.host_threads`),
    so that two workers on one machine do not each start a thread per core.
    None outside a Dask worker (the caller's default: every core)."""
    if not share:
        return None
    try:
        from distributed import get_worker
        from distributed.comm import get_address_host

        host = get_address_host(get_worker().address)
    except (ImportError, ValueError):
        return None
    from compositor.eval.reference import default_threads

    return max(1, default_threads() // max(1, share.get(host, 1)))


def open_runner(address: str | None = None, retries: int = DEFAULT_RETRIES
                ) -> InProcess | DaskRunner:
    """The runner for ``--scheduler`` (``$DASK_SCHEDULER_ADDRESS``): in-process without one."""
    where = scheduler_address(address)
    if where is None:
        return InProcess()
    return DaskRunner.connect(where, retries)


def add_scheduler_argument(parser: Any) -> None:
    """``--scheduler ADDRESS``: one spelling for every command that runs on a cluster."""
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="run the work on this Dask scheduler (tcp://HOST:8786; default: "
                             f"${SCHEDULER_ENV} if set, else in this process)")
