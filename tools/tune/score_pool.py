"""A pool of `troupe-run score` workers: in-process trials side by side.

Each worker is one `troupe-run score` process answering one JSON request
per line (docs/TUNING.md, "The worker"); a thread per worker feeds it from
one queue, so J workers keep J cores busy with no trial waiting on another.
Through a launcher (a shell command template around `{command}`, e.g. srun
on a Slurm allocation) the workers run wherever it starts them; requests and
answers still travel through its stdin and stdout.
"""

import json
import os
import queue
import shlex
import signal
import subprocess
import threading

SLURM_LAUNCHER = "srun --nodes=1 --ntasks=1 --exclusive --quiet {command}"


class WorkerError(RuntimeError):
    """A worker refused a request (its message names what is wrong) or died."""


class ScorePool:
    def __init__(self, troupe_run, jobs, launcher=None):
        if launcher:
            # In a session of its own, so that a stop can signal the launcher and what it started (srun
            # passes the signal on to its step); a worker's stdin closing is its end either way.
            command = ["/bin/sh", "-c", launcher.replace("{command}", shlex.join([troupe_run, "score"]))]
        else:
            command = [troupe_run, "score"]
        self._launched = bool(launcher)
        self._workers = [
            subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1,
                             start_new_session=self._launched)
            for _ in range(jobs)
        ]

    def close(self):
        for w in self._workers:
            if w.poll() is None:
                w.stdin.close()
                try:
                    w.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    self._stop(w)

    def kill(self):
        for w in self._workers:
            if w.poll() is None:
                self._stop(w)

    def _stop(self, worker):
        if not self._launched:
            worker.kill()
            return
        try:
            os.killpg(worker.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass

    def __enter__(self):
        return self

    def __exit__(self, kind, value, traceback):
        if kind is None:
            self.close()
        else:
            self.kill()

    def run(self, requests, on_answer):
        """Runs every request; on_answer(request, answer) is called, one at a
        time, as each ends (in no fixed order), with the worker's answer: its
        scores, or {"error": ...} for a request it refused. Raises WorkerError
        when a worker dies or anything else goes wrong, after the trials
        already running end."""
        todo = queue.Queue()
        for r in requests:
            todo.put(r)
        lock = threading.Lock()
        failures = []

        def serve(worker):
            while not failures:
                try:
                    request = todo.get_nowait()
                except queue.Empty:
                    return
                try:
                    worker.stdin.write(json.dumps(request) + "\n")
                    worker.stdin.flush()
                    line = worker.stdout.readline()
                    if not line:
                        failures.append(f"troupe-run score exited (status {worker.poll()}) on {json.dumps(request)}")
                        return
                    answer = json.loads(line)
                    with lock:
                        on_answer(request, answer)
                except Exception as e:  # a dead pipe, a garbled line, a failing callback: the run stops, saying why
                    failures.append(f"{type(e).__name__}: {e} (request {json.dumps(request)})")
                    return

        threads = [threading.Thread(target=serve, args=(w,), daemon=True) for w in self._workers]
        for t in threads:
            t.start()
        for t in threads:
            while t.is_alive():
                t.join(0.2)  # short joins, so that Ctrl-C reaches the main thread
        if failures:
            raise WorkerError(failures[0])
