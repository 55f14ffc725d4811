"""Command line: ``exu-vbi run ...`` and ``exu-vbi sweep ...``.

Every bad input ends in one line on stderr, ``exu-vbi: error: <what> ...``, and exit code 2,
before anything is computed or written.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

EXIT_USAGE = 2


class UsageError(Exception):
    """Bad command-line input (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(message)


def _float(name: str):  # noqa: ANN202
    """Argparse type: a float, with a one-line message naming nothing (argparse adds it)."""

    def conv(text: str) -> float:
        try:
            return float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number (got {text!r})")
    return conv


def _int(name: str):  # noqa: ANN202
    """Argparse type: an integer."""

    def conv(text: str) -> int:
        try:
            return int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer (got {text!r})")
    return conv


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``exu-vbi``."""
    p = _Parser(prog="exu-vbi", description="Vehicle-bridge interaction on Exudyn: the Tatra "
                "815 on the two-span bridge of Valaskova, Kucharova, Melcer (2020).")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    run = sub.add_parser("run", help="simulate one crossing and write history.csv, "
                         "extremes.csv, run.json")
    run.add_argument("--bridge", default="2dof", metavar="MODEL",
                     help="bridge model: 2dof (classical, §2.1) or fem (default 2dof)")
    run.add_argument("--speed", type=_float("--speed"), default=70.0, metavar="KMH",
                     help="vehicle speed in km/h (default 70)")
    run.add_argument("--out", required=True, metavar="DIR", help="output folder")
    run.add_argument("--solver", default="generalized_alpha",
                     help="generalized_alpha (default), newmark, dopri5 or rk44")
    run.add_argument("--step", type=_float("--step"), default=None, metavar="S",
                     help="integration step in s (default 0.001; dopri5: largest step, "
                     "default 0.01)")
    run.add_argument("--output-step", type=_float("--output-step"), default=None, metavar="S",
                     help="output period in s (default 0.001)")
    run.add_argument("--spectral-radius", type=_float("--spectral-radius"), default=0.9,
                     metavar="RHO", help="generalized-alpha spectral radius (default 0.9)")
    run.add_argument("--load-distribution", default="sine", metavar="NAME",
                     help="2dof load distribution Phi_F: sine (default, reproduces Table 1) "
                     "or linear (the hat function of Eq. 2)")
    run.add_argument("--elements-per-span", type=_int("--elements-per-span"), default=None,
                     metavar="N", help="fem: elements per span (default 20)")
    run.add_argument("--initial-state", default="paper", metavar="NAME",
                     help="vehicle initial state: paper (§5, default) or static")
    run.add_argument("--x0", type=_float("--x0"), default=0.0, metavar="M",
                     help="front axle position at t = 0 in m (default 0, the bridge start)")
    run.add_argument("--t-end", type=_float("--t-end"), default=None, metavar="S",
                     help="end time in s (default: the last axle leaves the bridge)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="change one parameter, e.g. vehicle.m1=23000, bridge.E=3.6e10, "
                     "bridge.spans=30,30 (repeatable; SI units as in exu_vbi.params)")
    _add_sweep_parser(sub)
    return p


def _add_sweep_parser(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    sw = sub.add_parser("sweep", help="the §7.1 speed sweep: w_max,1,1, delta and its "
                        "envelope per speed, into DIR/sweep.csv")
    sw.add_argument("--bridge", default="2dof", metavar="MODEL",
                    help="bridge model: 2dof (classical, §2.1) or fem (default 2dof)")
    sw.add_argument("--speeds", default="5:130:1", metavar="RANGE",
                    help="speeds in km/h: start:stop:step (stop included) or a comma list "
                    "(default 5:130:1, the paper's 2-DOF sweep; its FEM sweep is 5:130:5)")
    sw.add_argument("--out", required=True, metavar="DIR", help="sweep folder")
    sw.add_argument("--resume", action="store_true",
                    help="continue the sweep in DIR: compute only the missing speeds")
    sw.add_argument("--workers", type=_int("--workers"), default=None, metavar="N",
                    help="local worker processes (default: the number of cores; 1: in this "
                    "process)")
    sw.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run on a Dask distributed cluster, e.g. tcp://10.0.0.5:8786 "
                    "(needs the dask extra)")
    sw.add_argument("--connect-timeout", type=_float("--connect-timeout"), default=5.0,
                    metavar="S", help="seconds to wait for the scheduler (default 5)")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    sw.add_argument("--solver", default="generalized_alpha",
                    help="generalized_alpha (default), newmark, dopri5 or rk44")
    sw.add_argument("--step", type=_float("--step"), default=None, metavar="S",
                    help="integration step in s (default 0.001)")
    sw.add_argument("--load-distribution", default="sine", metavar="NAME",
                    help="2dof load distribution Phi_F: sine (default) or linear")
    sw.add_argument("--elements-per-span", type=_int("--elements-per-span"), default=None,
                    metavar="N", help="fem: elements per span (default 20)")
    sw.add_argument("--initial-state", default="paper", metavar="NAME",
                    help="vehicle initial state: paper (§5, default) or static")
    sw.add_argument("--t-end", type=_float("--t-end"), default=None, metavar="S",
                    help="end time in s (default: a few steps after the centre of gravity "
                    "leaves span 1); a speed whose run ends earlier fails")
    sw.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="change one parameter, as for 'run' (repeatable)")


def apply_settings(bridge: object, vehicle: object, items: Sequence[str]) -> tuple[object, object]:
    """Apply ``--set group.field=value`` items to the bridge and vehicle parameters."""
    import dataclasses

    groups = {"bridge": bridge, "vehicle": vehicle}
    for item in items:
        key, sep, text = item.partition("=")
        group, dot, name = key.strip().partition(".")
        if not sep or not dot:
            raise UsageError(f"--set takes group.field=value (got {item!r})")
        if group not in groups:
            raise UsageError(f"--set {key}: the group must be 'bridge' or 'vehicle'")
        obj = groups[group]
        names = [f.name for f in dataclasses.fields(obj)]  # type: ignore[arg-type]
        if name not in names:
            raise UsageError(f"--set {key}: unknown parameter; {group} has "
                             f"{', '.join(names)}")
        try:
            if name == "spans":
                value: object = tuple(float(v) for v in text.split(","))
            else:
                value = float(text)
        except ValueError:
            raise UsageError(f"--set {key}: must be a number (got {text!r})")
        try:
            groups[group] = dataclasses.replace(obj, **{name: value})  # type: ignore
        except ValueError as err:
            raise UsageError(f"--set {key}: {err}")
    return groups["bridge"], groups["vehicle"]


def _check_writable(out: str) -> tuple[Path, bool]:
    """Make sure ``out`` can be written; returns the path and whether it was created."""
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise UsageError(f"--out: {out!r} exists and is not a folder")
    created = not path.exists()
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".exu_vbi-probe-", dir=path)
        os.close(fd)
        os.remove(probe)
    except OSError as err:
        if created:
            _remove_empty(path)
        raise UsageError(f"--out: cannot write to {out!r} ({err.strerror or err})")
    return path, created


def _remove_empty(path: Path) -> None:
    try:
        path.rmdir()
    except OSError:
        pass


def _run(args: argparse.Namespace) -> int:
    from .params import BridgeParams, ClassicalModel, FemModel, SolverSettings, Tatra815
    from .spec import RunSpec

    name = args.bridge
    try:
        if name in ("2dof", "classical"):
            if args.elements_per_span is not None:
                raise UsageError("--elements-per-span applies to --bridge fem only")
            model: object = ClassicalModel(load_distribution=args.load_distribution)
        elif name == "fem":
            kw = {} if args.elements_per_span is None else {
                "elements_per_span": args.elements_per_span}
            model = FemModel(**kw)
        else:
            raise UsageError(f"--bridge must be one of '2dof', 'fem' (got {name!r})")
        solver = SolverSettings(method=args.solver, step=args.step,
                                output_step=args.output_step,
                                spectral_radius=args.spectral_radius)
        bridge, vehicle = apply_settings(BridgeParams(), Tatra815(), args.set)
        spec = RunSpec(bridge=bridge, model=model, vehicle=vehicle,  # type: ignore[arg-type]
                       speed_kmh=args.speed, solver=solver,
                       initial_state=args.initial_state, x0=args.x0, t_end=args.t_end)
    except ValueError as err:
        raise UsageError(_cli_names(str(err)))
    out, created = _check_writable(args.out)
    from .simulation import build, solve

    try:
        result = solve(build(spec))
    except BaseException:
        if created:
            _remove_empty(out)
        raise
    result.save(out)
    print(f"exu-vbi run: {spec.model.name} bridge, {spec.speed_kmh:g} km/h, "
          f"{spec.solver.method}, {result.stats['steps']} steps in "
          f"{result.stats['solve_s']:.3f} s")
    print(f"{'quantity':<16}{'value [mm]':>14}{'time [s]':>12}")
    for e in result.extremes():
        print(f"{e.quantity:<16}{e.value:>14.6f}{e.time:>12.4f}")
    if result.message:
        print(f"warning: {result.message}", file=sys.stderr)
    print(f"wrote {out / 'history.csv'}, {out / 'extremes.csv'}, {out / 'run.json'}")
    return 0 if result.success else 1


def _sweep(args: argparse.Namespace) -> int:
    from .params import BridgeParams, ClassicalModel, FemModel, SolverSettings, Tatra815
    from .spec import RunSpec
    from .sweep import SweepError, check_folder, connect, parse_speeds, sweep

    try:
        speeds = parse_speeds(args.speeds, "--speeds")
        if args.bridge in ("2dof", "classical"):
            if args.elements_per_span is not None:
                raise UsageError("--elements-per-span applies to --bridge fem only")
            model: object = ClassicalModel(load_distribution=args.load_distribution)
        elif args.bridge == "fem":
            kw = {} if args.elements_per_span is None else {
                "elements_per_span": args.elements_per_span}
            model = FemModel(**kw)
        else:
            raise UsageError(f"--bridge must be one of '2dof', 'fem' (got {args.bridge!r})")
        if args.workers is not None and args.workers < 1:
            raise UsageError(f"--workers must be >= 1 (got {args.workers})")
        if args.workers is not None and args.scheduler is not None:
            raise UsageError("--workers and --scheduler exclude each other (the cluster has "
                             "its own workers)")
        if not args.connect_timeout > 0:
            raise UsageError(f"--connect-timeout must be > 0 s (got {args.connect_timeout:g})")
        bridge, vehicle = apply_settings(BridgeParams(), Tatra815(), args.set)
        spec = RunSpec(bridge=bridge, model=model, vehicle=vehicle,  # type: ignore[arg-type]
                       speed_kmh=speeds[0], solver=SolverSettings(method=args.solver,
                                                                  step=args.step),
                       initial_state=args.initial_state, t_end=args.t_end)
        check_folder(args.out, spec, speeds, resume=args.resume)
    except ValueError as err:  # SweepError too
        raise UsageError(_cli_names(str(err))) from None
    out, created = _check_writable(args.out)
    client = None
    try:
        if args.scheduler is not None:
            try:
                client = connect(args.scheduler, timeout=args.connect_timeout)
            except (ConnectionError, ImportError) as err:
                raise UsageError(f"--scheduler: {err}") from None
        try:
            res = sweep(spec, speeds, out=out, resume=args.resume, client=client,
                        workers=args.workers, progress=not args.no_progress)
        except SweepError as err:
            raise UsageError(str(err)) from None
    except BaseException:
        if created:
            _remove_empty(out)  # only if nothing was written into it
        raise
    finally:
        if client is not None:
            client.close()
    where = (f"Dask scheduler {args.scheduler}" if client is not None else
             f"{res.stats['workers']} local worker(s)")
    print(f"exu-vbi sweep: {spec.model.name} bridge, {len(speeds)} speeds "
          f"{min(speeds):g}-{max(speeds):g} km/h: {len(res.computed)} computed, "
          f"{len(speeds) - len(res.computed)} already done, {len(res.errors)} failed; "
          f"{res.seconds:.1f} s on {where}")
    print(f"w_s = {1e3 * res.w_static:.6f} mm (front axle at {res.x_static:.3f} m), "
          f"T(1) = {res.first_period:.6f} s ({1 / res.first_period:.4f} Hz)")
    if res.rows:
        top = max(res.rows, key=lambda r: r["delta"])
        print(f"largest delta {top['delta']:.4f} at {top['speed_kmh']:g} km/h "
              f"(w_max,1,1 = {top['w_max_mm']:.6f} mm, x_GC/l1 = {top['x_gc_over_l1']:.3f})")
    for s, msg in sorted(res.errors.items()):
        print(f"exu-vbi sweep: {s:g} km/h failed: {msg}", file=sys.stderr)
    names = "sweep.csv" + (", sweep_errors.csv" if res.errors else "")
    print(f"wrote {', '.join(str(out / n) for n in names.split(', '))}")
    return 0 if res.ok else 1


_CLI_NAMES = {"speed must": "--speed must", "step must": "--step must",
              "output_step must": "--output-step must", "solver must": "--solver must",
              "load_distribution must": "--load-distribution must",
              "spectral_radius must": "--spectral-radius must",
              "t_end must": "--t-end must", "x0 must": "--x0 must",
              "elements_per_span must": "--elements-per-span must",
              "initial_state must": "--initial-state must"}


def _cli_names(msg: str) -> str:
    """Name the command-line option rather than the Python field in a message."""
    for k, v in _CLI_NAMES.items():
        if msg.startswith(k):
            return v + msg[len(k):]
    return msg


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``exu-vbi``; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return EXIT_USAGE
        if args.command == "run":
            return _run(args)
        if args.command == "sweep":
            return _sweep(args)
        raise UsageError(f"unknown command {args.command!r}")
    except UsageError as err:
        print(f"exu-vbi: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("exu-vbi: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. head: not an error
        sys.stdout = open(os.devnull, "w")
        return 0
    except RuntimeError as err:  # SimulationError: the solver did not reach the end
        print(f"exu-vbi: error: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
