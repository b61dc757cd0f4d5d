#!/usr/bin/python3
"""troupe-tune: finds an algorithm's best parameters by simulation (docs/TUNING.md).

    tools/troupe tune --algorithm timer [--world worlds/env1.yaml ...] [--budget 2000] [--jobs 2]

Each candidate parameter set runs K trials (seeds) on each world, in process
and in parallel (`troupe-run score` workers; with --slurm they are job steps
of the Slurm allocation the tuner runs in, with --launcher they run wherever
it starts them); its value is the mean, or a low quantile, of their
Util_Final (or of Util at a horizon). CMA-ES (the `cmaes`
library, Debian's python3-cmaes) proposes the candidates a generation at a
time; candidate 0 is the study's own parameters, so every study measures them
on the same seeds. The study lives in OUT (state.pkl after every step,
evaluations.jsonl after every trial): stop it at any time, even with kill -9,
and run the same command to go on; it then proposes and finds exactly what
an unbroken run would. At the end
the best candidate and the study's parameters run again on fresh seeds
(the tuning seeds flatter the winner), and OUT holds best.yaml (a parameter
file for troupe-robot --params and experiment files), table.md,
convergence.png and tune.json.
"""

import argparse
import hashlib
import json
import math
import os
import pickle
import sys
import time

import cmaes
import numpy as np

from score_pool import SLURM_LAUNCHER, ScorePool, WorkerError
import tune_report

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import troupe_keys  # noqa: E402

# When --tune names nothing, an algorithm tunes its own keys (troupe-run keys
# lists them), each over the range here, or over its whole accepted range when
# this names none: the three alarms up to 6,000 steps (10 simulated minutes,
# about what a Standard team needs to bring all 24 pucks of env1 home); PIgnore
# and PDrop per colour up to 0.5 (past that a robot hardly ever grasps, or
# keeps, a puck of that colour, and the trial cannot end).
SEARCH_RANGES = {
    **{f"timer.alarm_steps.{c}": (0, 6000) for c in ("red", "green", "blue")},
    **{f"probabilistic.{p}.{c}": (0.0, 0.5) for p in ("p_ignore", "p_drop") for c in ("red", "green", "blue")},
}


def fail(message):
    print(f"troupe-tune: {message}", file=sys.stderr)
    sys.exit(2)


def derived_seed(*parts):
    """A 63-bit seed named by its parts, the same on every machine."""
    return int.from_bytes(hashlib.sha256("/".join(map(str, parts)).encode()).digest()[:8], "big") >> 1


def trial_seeds(seed, purpose, count):
    """world -> its count trial seeds for a purpose ("tune": every candidate's; "evaluate": the fresh ones)."""
    return lambda world: [derived_seed(seed, purpose, os.path.basename(world), k) for k in range(count)]


def parse_args(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    p = argparse.ArgumentParser(prog="troupe-tune", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--algorithm", required=True, help="an algorithm of the controllers (troupe-run keys lists them)")
    p.add_argument("--world", action="append", help="a world file (repeatable; default worlds/env1.yaml)")
    p.add_argument("--tune", action="append", default=[], metavar="KEY[=LO:HI]",
                   help="a world or parameter key to tune, with its range (default: the algorithm's own, see docs/TUNING.md)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a world or parameter key held at another value in every trial (a reading)")
    p.add_argument("--seeds", type=int, default=5, help="trials per candidate and world (K; default 5)")
    p.add_argument("--budget", type=int, default=2000, help="trials in all for the search (default 2000)")
    p.add_argument("--objective", default="util_final",
                   help="util_final (the study's metric, at the trial's end) or util_at:H (Util_Final as it stood at H s)")
    p.add_argument("--statistic", default="mean", help="mean, or qNN: the NN-th percentile over the trials (e.g. q10)")
    p.add_argument("--time-limit-s", type=float, default=0.0,
                   help="the trials' time limit (0: the world's own; a trial still running then is truncated)")
    p.add_argument("--robots", type=int, default=0, help="team size (0: the world's own robots)")
    p.add_argument("--eval-seeds", type=int, default=20, help="fresh trials per world for the final comparison (default 20)")
    p.add_argument("--jobs", "-j", type=int, help="trials side by side (default: the core count; with --slurm, the allocation's tasks)")
    p.add_argument("--launcher", metavar="TEMPLATE",
                   help="start each troupe-run score worker through this shell command template, {command} being its "
                        "command line (e.g. on other hosts: the same paths there)")
    p.add_argument("--slurm", action="store_true",
                   help="run the workers as job steps of the Slurm allocation this runs in (salloc or sbatch): "
                        f"--launcher '{SLURM_LAUNCHER}'")
    p.add_argument("--seed", type=int, default=2007, help="the study's seed: trial seeds and the sampler's draws")
    p.add_argument("--out", help="the study's folder (default results/tune/<algorithm>-<worlds>)")
    p.add_argument("--bin", default=os.path.join(root, "build", "bin"), help="where troupe-run is")
    p.add_argument("--no-plot", action="store_true", help="do not draw convergence.png")
    a = p.parse_args(argv)
    a.world = [os.path.abspath(w) for w in (a.world or [os.path.join(root, "worlds", "env1.yaml")])]
    if a.slurm:
        if a.launcher:
            fail("--slurm and --launcher: give one (--slurm is a launcher through srun)")
        if not os.environ.get("SLURM_JOB_ID"):
            fail("--slurm: not inside a Slurm allocation (no SLURM_JOB_ID); run it under salloc or in an sbatch script")
        a.launcher = SLURM_LAUNCHER
        if a.jobs is None:
            a.jobs = _whole(os.environ.get("SLURM_NTASKS", "")) or 1
    if a.launcher is not None and "{command}" not in a.launcher:
        fail(f"--launcher must contain {{command}} (got {a.launcher!r})")
    if a.jobs is None:
        a.jobs = os.cpu_count() or 1
    for w in a.world:
        if not os.path.isfile(w):
            fail(f"--world: no such world file: {w}")
    if a.seeds < 1 or a.budget < 1 or a.eval_seeds < 0 or a.jobs < 1:
        fail("--seeds, --budget and --jobs must be at least 1, --eval-seeds at least 0")
    horizon = _number(a.objective[8:]) if a.objective.startswith("util_at:") else None
    if a.objective != "util_final" and not (horizon is not None and horizon > 0):
        fail(f"--objective must be util_final or util_at:H with H > 0 s (got {a.objective})")
    percentile = _number(a.statistic[1:]) if a.statistic.startswith("q") else None
    if a.statistic != "mean" and not (percentile is not None and 0 <= percentile <= 100):
        fail(f"--statistic must be mean or qNN with NN from 0 to 100 (got {a.statistic})")
    if horizon is not None and 0 < a.time_limit_s < horizon:
        fail(f"--objective {a.objective}: the trials stop at --time-limit-s {a.time_limit_s:g}, before the horizon")
    if a.out is None:
        names = "+".join(os.path.splitext(os.path.basename(w))[0] for w in a.world)
        a.out = os.path.join("results", "tune", f"{a.algorithm}-{names}")
    a.troupe_run = os.path.join(a.bin, "troupe-run")
    if not os.access(a.troupe_run, os.X_OK):
        fail(f"no troupe-run in {a.bin} (build first: tools/troupe build, or give --bin)")
    return a


def _whole(text):
    """The whole number text spells, or None."""
    return int(text) if text.isdigit() else None


def _number(text):
    """The number text spells, or None."""
    try:
        return float(text)
    except ValueError:
        return None


def search_space(args, keys):
    """{key: (low, high, integer, study's value)} from --tune, or the algorithm's own keys
    (keys: what troupe-run keys says)."""
    table = keys.keys
    wanted = {}
    if not args.tune:
        own = keys.keys_of(args.algorithm)
        if not own:
            fail(f"{args.algorithm} has no parameters of its own to tune (troupe-run keys lists none); "
                 "name some with --tune KEY[=LO:HI]")
        wanted = {k["key"]: SEARCH_RANGES.get(k["key"], (k["min"], k["max"])) for k in own}
    for item in args.tune:
        key, _, bounds = item.partition("=")
        if key not in table:
            fail(f"--tune {key}: neither a world key nor a parameter key (troupe-run keys lists them)")
        if bounds:
            lo, sep, hi = bounds.partition(":")
            if not sep or _number(lo) is None or _number(hi) is None:
                fail(f"--tune {item}: give the range as KEY=LO:HI")
            wanted[key] = (float(lo), float(hi))
        else:
            wanted[key] = (table[key]["min"], table[key]["max"])
    space = {}
    for key, (lo, hi) in wanted.items():
        k = table[key]
        if not (k["min"] <= lo < hi <= k["max"]):
            fail(f"--tune {key}: the range must lie within {k['min']:g} to {k['max']:g} and not be empty (got {lo:g}:{hi:g})")
        default = k["default"]
        if default is None or not (lo <= default <= hi):
            fail(f"--tune {key}: the range {lo:g}:{hi:g} must hold the study's value ({default})")
        space[key] = (lo, hi, k["integer"], default)
    if len(space) < 2:
        fail("CMA-ES needs at least two keys to tune")
    return space


def held_settings(args, table):
    held = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep or key not in table or _number(value) is None:
            fail(f"--set {item}: give KEY=VALUE with a world or parameter key (troupe-run keys lists them)")
        held[key] = int(float(value)) if table[key]["integer"] and float(value).is_integer() else float(value)
    return held


def requests_for(args, settings, seeds_of, purpose, candidate):
    """The trial requests of one candidate: every world, every seed of the purpose."""
    horizons = [float(args.objective[8:])] if args.objective.startswith("util_at:") else [1800.0, 3600.0]
    out = []
    for w, world in enumerate(args.world):
        for k, seed in enumerate(seeds_of(world)):
            out.append({"id": [candidate, w, k, purpose], "world": world,
                        "algorithm": args.algorithm, "seed": seed, "set": settings, "robots": args.robots,
                        "time_limit_s": args.time_limit_s, "horizons_s": horizons})
    return out


def trial_value(args, answer):
    """A trial's score; a refused one (an impossible candidate) scores 0, the metric's least."""
    if "error" in answer:
        return 0.0
    if args.objective == "util_final":
        return answer["util_final"]
    at = {float(k): v for k, v in answer["util_at"].items()}.get(float(args.objective[8:]))
    return at if at is not None else answer["util_final"]  # a trial that ended before the horizon, as it ended


def statistic(args, values):
    if args.statistic == "mean":
        return float(np.mean(values))
    return float(np.quantile(values, float(args.statistic[1:]) / 100.0))


class Progress:
    """One line on stderr: trials done of the budget, best so far, speed, time left."""

    def __init__(self, total, done=0):
        self.total, self.done, self.started, self.first = total, done, time.monotonic(), done
        self.best, self.best_number = None, None
        self.tty = sys.stderr.isatty()

    def step(self, n=1):
        self.done += n
        self.show()

    def show(self, final=False):
        elapsed = time.monotonic() - self.started
        rate = (self.done - self.first) / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("nan")
        width = 30
        filled = min(width, width * self.done // max(1, self.total))
        best = f"best {self.best:.2f} (candidate {self.best_number})" if self.best is not None else "best -"
        eta = f"{int(left // 60)}m{int(left % 60):02d}s" if math.isfinite(left) else "?"
        line = f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} trials, {best}, {rate:.1f} trials/s, ETA {eta}"
        if self.tty:
            print("\r" + line, end="\n" if final else "", file=sys.stderr, flush=True)
        elif final or self.done % 100 == 0:
            print(line, file=sys.stderr, flush=True)


class Study:
    """The search's state in OUT/state.pkl: the CMA-ES optimizer, the
    generation asked and not yet told, and every candidate told. Saved
    (atomically) after each ask and each tell."""

    def __init__(self, args, space, config):
        self.path = os.path.join(args.out, "state.pkl")
        os.makedirs(args.out, exist_ok=True)
        if os.path.exists(self.path):
            with open(self.path, "rb") as f:
                state = pickle.load(f)
            if state["config"] != config:
                diff = sorted(k for k in set(state["config"]) | set(config) if state["config"].get(k) != config.get(k))
                fail(f"{args.out} holds a study with other settings ({', '.join(diff)}); use another --out")
            self.__dict__.update(state)
            return
        self.config = config
        lo = np.array([v[0] for v in space.values()], dtype=float)
        hi = np.array([v[1] for v in space.values()], dtype=float)
        x0 = (np.array([v[3] for v in space.values()], dtype=float) - lo) / (hi - lo)
        # In the unit cube (each key scaled by its range), from the study's parameters, with
        # a step of a sixth of every range (Optuna's default for its CMA-ES sampler).
        self.optimizer = cmaes.CMA(mean=x0, sigma=1 / 6, bounds=np.array([[0.0, 1.0]] * len(space)),
                                   seed=derived_seed(args.seed, "cma") % (2 ** 32))
        self.asked = None      # [(candidate number, x)] of the generation being evaluated
        self.search_s = 0.0    # wall time spent on candidates told, over every run
        self.told = [{"number": 0, "generation": -1, "x": list(map(float, x0)), "value": None}]  # 0: the study's
        self.save()

    def save(self):
        state = {k: getattr(self, k) for k in ("config", "optimizer", "asked", "told", "search_s")}
        tmp = self.path + ".tmp"
        with open(tmp, "wb") as f:
            pickle.dump(state, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.path)

    @property
    def popsize(self):
        return self.optimizer.population_size

    def ask(self, seed):
        """The next generation's candidates (the saved ones, when asked before a stop)."""
        if self.asked is None:
            # Its draws depend on the study's seed and the generation only (as Optuna's sampler reseeds it).
            self.optimizer._rng.seed(derived_seed(seed, "generation", self.optimizer.generation) % (2 ** 32))
            first = 1 + self.optimizer.generation * self.popsize
            self.asked = [(first + i, list(map(float, self.optimizer.ask()))) for i in range(self.popsize)]
            self.save()
        return self.asked

    def tell(self, values, seconds):
        """values: {candidate number: value} for every candidate asked (CMA-ES minimises, troupe maximises)."""
        self.search_s += seconds
        generation = self.optimizer.generation
        self.optimizer.tell([(np.array(x), -values[n]) for n, x in self.asked])
        self.told += [{"number": n, "generation": generation, "x": x, "value": values[n]} for n, x in self.asked]
        self.asked = None
        self.save()

    def best(self):
        return max((c for c in self.told if c["value"] is not None), key=lambda c: (c["value"], -c["number"]))


def build_digest(path):
    """troupe-run's digest: another build may run other trials, so a study is not resumed across builds."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def read_log(path):
    """Every answer of evaluations.jsonl by its request id; the half-written last line of a killed
    run is cut off first, so that the next answer starts a line of its own."""
    cache = {}
    if not os.path.exists(path):
        return cache
    with open(path, "rb") as f:
        data = f.read()
    whole = data[: data.rfind(b"\n") + 1]
    if len(whole) != len(data):
        with open(path, "r+b") as f:
            f.truncate(len(whole))
    for line in whole.decode().splitlines():
        if line.strip():
            e = json.loads(line)
            cache[tuple(e["request"]["id"])] = e
    return cache


def main(argv):
    args = parse_args(argv)
    try:
        keys = troupe_keys.load(args.bin)
    except troupe_keys.KeysError as e:
        fail(str(e))
    if args.algorithm not in keys.names:
        fail(f"--algorithm {args.algorithm}: no such algorithm (troupe-run keys lists {', '.join(keys.names)})")
    table = keys.keys
    space = search_space(args, keys)
    held = held_settings(args, table)
    config = {"algorithm": args.algorithm, "worlds": args.world, "space": {k: list(v) for k, v in space.items()},
              "set": held, "seeds": args.seeds, "objective": args.objective, "statistic": args.statistic,
              "time_limit_s": args.time_limit_s, "robots": args.robots, "seed": args.seed,
              "build": build_digest(args.troupe_run)}
    study = Study(args, space, config)
    per_candidate = args.seeds * len(args.world)
    generations = max(1, math.ceil((args.budget // per_candidate - 1) / study.popsize))
    total = (1 + generations * study.popsize) * per_candidate
    log_path = os.path.join(args.out, "evaluations.jsonl")
    cache = read_log(log_path)
    tuning_seeds = trial_seeds(args.seed, "tune", args.seeds)

    def settings_of(x):
        """A candidate (a point of the unit cube) as the keys it sets, whole numbers rounded."""
        s = dict(held)
        for (key, (lo, hi, integer, _)), u in zip(space.items(), x):
            v = lo + (hi - lo) * min(1.0, max(0.0, u))
            s[key] = float(round(v)) if integer else v
        return s

    told = [c for c in study.told if c["value"] is not None]
    progress = Progress(total, len(told) * per_candidate)
    if told:
        b = study.best()
        progress.best, progress.best_number = b["value"], b["number"]
    started = time.monotonic()
    ran = 0
    refused = {}  # candidate number -> why its trials were refused
    with ScorePool(args.troupe_run, args.jobs, args.launcher) as pool, open(log_path, "a") as log:

        def run(requests, on_answer):
            """Runs the requests the log does not answer already; on_answer(request, answer) for all."""
            todo = []
            for r in requests:
                hit = cache.get(tuple(r["id"]))
                if hit is not None and hit["request"] == r:
                    on_answer(r, hit["answer"], False)
                else:
                    todo.append(r)

            def ran_now(request, answer):
                log.write(json.dumps({"request": request, "answer": answer}) + "\n")
                log.flush()
                os.fsync(log.fileno())
                on_answer(request, answer, True)

            pool.run(todo, ran_now)

        def evaluate(candidates):
            """{number: value} of the candidates [(number, x)]."""
            answers = {}

            def on_answer(request, answer, new):
                nonlocal ran
                number, w, k, _ = request["id"]
                if "error" in answer:
                    if number == 0:  # the study's own parameters: the set-up is wrong, not the candidate
                        raise WorkerError(f"{answer['error']} (request {json.dumps(request)})")
                    refused.setdefault(number, answer["error"])
                answers[(number, w, k)] = answer
                ran += new
                progress.step()

            run([r for number, x in candidates for r in requests_for(args, settings_of(x), tuning_seeds, "tune", number)], on_answer)
            values = {}
            for number, _ in candidates:
                # In world and seed order, whatever order the workers answered in: the same sum every run.
                mine = [answers[key] for key in sorted(answers) if key[0] == number]
                values[number] = statistic(args, [trial_value(args, a) for a in mine])
                if progress.best is None or values[number] > progress.best:
                    progress.best, progress.best_number = values[number], number
            progress.show()
            return values

        if study.told[0]["value"] is None:
            t0 = time.monotonic()
            study.told[0]["value"] = evaluate([(0, study.told[0]["x"])])[0]
            study.search_s += time.monotonic() - t0
            study.save()
        while study.optimizer.generation < generations:
            t0 = time.monotonic()
            candidates = study.ask(args.seed)
            values = evaluate(candidates)
            study.tell(values, time.monotonic() - t0)
        progress.show(final=True)
        search_s = time.monotonic() - started
        if ran:
            print(f"troupe-tune: {ran} trials in {search_s:.0f} s with {args.jobs} jobs: "
                  f"{ran / search_s * 600:.0f} trials per 10 minutes", file=sys.stderr)
        if refused:
            print(f"troupe-tune: {len(refused)} candidates could not run (scored 0), e.g. candidate "
                  f"{min(refused)}: {refused[min(refused)]}", file=sys.stderr)

        # The best and the study's parameters again, on seeds the search never saw.
        best, baseline = study.best(), study.told[0]
        fresh = {"tuned": [[] for _ in args.world], "study": [[] for _ in args.world]}
        eval_seeds = trial_seeds(args.seed, "evaluate", args.eval_seeds)
        requests = []
        for name, c in (("tuned", best), ("study", baseline)):
            requests += requests_for(args, settings_of(c["x"]), eval_seeds, name, c["number"])
        fresh_progress = Progress(len(requests))
        got = {}

        def on_fresh(request, answer, new):
            got[tuple(request["id"])] = trial_value(args, answer)
            fresh_progress.step()

        if requests:
            print("troupe-tune: the best and the study's parameters on fresh seeds", file=sys.stderr)
            run(requests, on_fresh)
            fresh_progress.show(final=True)
        for (number, w, k, purpose) in sorted(got, key=lambda i: (i[3], i[1], i[2])):
            fresh[purpose][w].append(got[(number, w, k, purpose)])
    tune_report.write(args, study, space, settings_of, fresh, per_candidate, table)
    print(f"troupe-tune: best {best['value']:.2f} (candidate {best['number']}); parameter file "
          f"{os.path.join(args.out, 'best.yaml')}; table {os.path.join(args.out, 'table.md')}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except WorkerError as e:
        fail(str(e))
    except KeyboardInterrupt:
        print("\ntroupe-tune: stopped; run the same command to go on from where it stopped", file=sys.stderr)
        sys.exit(130)
