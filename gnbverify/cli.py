"""Command-line interface: ``gnbverify <command>``.

* ``gnbverify run [PATHS...]``: verify requirements over their scenarios, write ``reports/<run-id>/``;
* ``gnbverify validate [PATHS...]``: check requirements and the scenarios they draw on, run nothing;
* ``gnbverify list [PATHS...]``: the requirements, their checks with their parameters, thresholds and case counts;
* ``gnbverify merge RUN_DIR...``: combine the run folders of ``run --shard K/N`` into one report;
* ``gnbverify compare RUN_A RUN_B``: run B against run A, per requirement (exit 1 when a shall got worse);
* ``gnbverify checks``: the check kinds with their parameters, units and defaults;
* ``gnbverify simulate SCENARIO.yaml --case N``: case N of a scenario (as ``run`` numbers it), its time series and plots.

Exit codes: :mod:`gnbverify.exit_codes` (0 pass, 1 fail or a case crashed, 2 configuration,
usage or output error, 3 internal error, 130 interrupted).
"""

from __future__ import annotations

import argparse
import signal
import sys
import traceback

from . import __version__
from . import exit_codes
from .orbit import command as lifetime_command
from .simulation import command as simulation_command


class _UsageError(Exception):
    """A bad command-line value that argparse cannot catch."""


EXIT_OK, EXIT_FAILED, EXIT_CONFIG = exit_codes.OK, exit_codes.FAILED, exit_codes.USAGE


def _add_inputs(p: argparse.ArgumentParser) -> None:
    p.add_argument("paths", nargs="*", default=["requirements/"], help="requirement YAML files or folders "
                   "(default: requirements/)")
    p.add_argument("--scenarios", action="append", metavar="DIR",
                   help="scenario folder or file (repeatable; default: scenarios/)")


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="gnbverify",
        description="Verify the GNB/BRITE ADCS design against its mission requirements.",
        epilog=exit_codes.HELP, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"gnbverify {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    run = sub.add_parser("run", help="run requirement checks over their scenarios and write a report",
                         epilog=exit_codes.HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_inputs(run)
    run.add_argument("--out", default="reports", metavar="DIR", help="report folder (default: reports/)")
    run.add_argument("--profile", default="quick", choices=["quick", "full", "sensitivity"],
                     help="case-count profile, or sensitivity: the quick cases over every assumption's range "
                          "(default: quick)")
    run.add_argument("--only", nargs="+", default=[], metavar="ID", help="verify only these requirement ids")
    run.add_argument("--case", metavar="SCENARIO/INDEX", help="re-run exactly one case (identical numbers)")
    run.add_argument("--seed", type=int, help="replace every scenario's seed")
    run.add_argument("--workers", type=int, default=None, metavar="N",
                     help="parallel worker processes (default: the CPUs this process may use)")
    run.add_argument("--cluster", metavar="local:N", help="run the cases on a Dask LocalCluster of N workers "
                     "(needs the dask extra)")
    run.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run the cases on an existing Dask cluster")
    run.add_argument("--shard", metavar="K/N", help="run only shard K of N (1 <= K <= N); combine with merge")
    run.add_argument("--resume", nargs="?", const="", metavar="RUN_DIR",
                     help="finish an interrupted run (default: OUT/latest), running only its unfinished cases")
    run.add_argument("--case-timeout", type=float, metavar="SECONDS",
                     help="stop a case that runs longer (counts as a lost try; default: no limit)")
    run.add_argument("--max-tries", type=int, default=2, metavar="N",
                     help="tries of a case whose worker dies or times out before it is an ERROR (default: 2)")
    run.add_argument("--keep-timeseries", choices=["failing", "worst", "all"], metavar="failing|worst|all",
                     help="keep the whole time series of the failing cases, of each requirement's worst case, or of "
                     "every case in the run folder (Parquet with the parquet extra, else CSV)")
    run.add_argument("--baseline", metavar="RUN_DIR", help="compare this run against a finished run at the end "
                     "(as gnbverify compare); the exit code is then 1 only when a shall got worse")
    run.add_argument("--strict", action="store_true", help="exit 1 when a shall is inconclusive (or misses its "
                     "evidence)")
    run.add_argument("--quiet", action="store_true", help="no progress bar or summary table")
    validate = sub.add_parser("validate", help="check requirements and their scenarios; run nothing")
    _add_inputs(validate)
    lst = sub.add_parser("list", help="list the requirements with their checks, parameters and case counts")
    _add_inputs(lst)
    merge = sub.add_parser("merge", help="combine the run folders of the shards of one run into one report")
    merge.add_argument("run_dirs", nargs="+", metavar="RUN_DIR", help="the run folders of shards 1..N")
    merge.add_argument("--out", default="reports", metavar="DIR", help="report folder (default: reports/)")
    merge.add_argument("--strict", action="store_true", help="exit 1 when a shall is inconclusive")
    merge.add_argument("--quiet", action="store_true", help="no summary table")
    compare = sub.add_parser("compare", help="compare run B against run A, requirement by requirement (exit 1 when "
                             "a shall got worse)", formatter_class=argparse.RawDescriptionHelpFormatter,
                             epilog="exit codes: 0 no shall got worse; 1 a shall got worse; 2 a run folder is "
                             "missing or unreadable")
    compare.add_argument("run_a", metavar="RUN_A", help="the baseline run folder (or a folder with a 'latest' link)")
    compare.add_argument("run_b", metavar="RUN_B", help="the run folder compared against it")
    compare.add_argument("--out", metavar="DIR", default=None,
                         help="where compare.html and compare.json go (default: reports/compare/<A>_vs_<B>)")
    compare.add_argument("--quiet", action="store_true", help="print only the count of requirements that got worse")
    checks = sub.add_parser("checks", help="list the check kinds with their parameters, units and defaults")
    checks.add_argument("--markdown", action="store_true", help="as the README's Markdown table")
    simulation_command.add_parser(sub)
    lifetime_command.add_parser(sub)
    return parser


def _fmt(x) -> str:
    import math

    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float):
        return "inf" if math.isinf(x) else f"{x:.4g}"
    return str(x)


def _summary(data, quiet: bool, case: str | None = None) -> None:
    if not quiet:
        _verdict_lines(data)
        if case:
            _case_lines(data)
    for rid, why in data.plan.left_out.items():
        by = f" by --case {case}" if case else " in this profile"
        print(f"gnbverify: note: {rid} is not run{by}: {why}", file=sys.stderr)
    if not data.complete:
        p = data.provenance
        print(f"gnbverify: INCOMPLETE: interrupted after {p['cases_finished']} of {p['cases_planned']} cases; the "
              f"report is marked INCOMPLETE; finish the run with: gnbverify run ... --resume {data.folder}",
              file=sys.stderr)
    print(f"report: {data.folder}", file=sys.stderr)


def _verdict_lines(data) -> None:
    """One line per requirement; below it its groups (scenario x grid point) when it has several,
    and the summary of what drives its failures (from the report's ``results.json``)."""
    import json

    from .reports.groups import group_rows, grids_of

    by_id = {r.id: r for r in data.plan.requirements}
    grids = grids_of(data.outcomes)
    results = json.loads((data.folder / "results.json").read_text(encoding="utf-8"))
    for _, r in data.table.iterrows():
        unit = f" {r['unit']}" if r["unit"] else ""
        worst = "" if r["worst"] is None else f"  worst {_fmt(r['worst'])}{unit} (margin {_fmt(r['margin'])}{unit})"
        median = "" if r["median"] is None else f", median {_fmt(r['median'])}{unit}"
        beside = f" ({r['verdict_valid_cases']} over the cases without error)" if r["verdict_valid_cases"] else ""
        counts = f"  [{r['cases_failed']}/{r['cases_run']} failed{median}]" if by_id[r["id"]].active else ""
        also = f"  (beside it, not judged: {r['also']})" if r.get("also") else ""
        print(f"{r['verdict']:<13} {r['id']:<14} {r['level']:<6}{worst}{counts}{beside}{also}")
        req = by_id[r["id"]]
        groups = group_rows(req, data.case_metrics.get(req.id, []), grids) if req.active else []
        if len(groups) > 1:
            for g in groups:
                print(f"{'':<13}   {g['label']}: {g['verdict']}, {g['failed']}/{g['cases']} failed"
                      + (f", {g['errors']} errors" if g["errors"] else "")
                      + (f", worst {_fmt(g['worst'])}{unit}, median {_fmt(g['median'])}{unit}" if g["worst"] is not None
                         else ""))
        drivers = results.get("drivers", {}).get(req.id)
        if drivers and drivers["drivers"]:
            print(f"{'':<13}   {drivers['summary']}")


def _case_lines(data) -> None:
    """``run --case``: each metric of the case in its threshold's unit (and exact, in SI)."""
    by_id = {r.id: r for r in data.plan.requirements}
    for o in data.outcomes:
        for rid, m in o.metrics.items():
            req = by_id[rid]
            unit = f" {req.unit}" if req.unit else ""
            result = "pass" if req.check.passes(m, req.threshold) else "fail"
            print(f"case {o.spec.case_id} seed {o.spec.seed}: {rid} = {req.to_unit(m):.10g}{unit} ({result}; "
                  f"SI {m!r})")
        for rid, err in o.errors.items():
            print(f"case {o.spec.case_id} seed {o.spec.seed}: {rid} ERROR {err}")
        if o.error:
            print(f"case {o.spec.case_id} seed {o.spec.seed}: ERROR {o.error}")


def _sigterm_interrupts(signum, frame):
    """A batch system's SIGTERM stops a run the way Ctrl-C does (finished cases kept, INCOMPLETE report)."""
    raise KeyboardInterrupt


def cmd_run(args: argparse.Namespace, argv: list[str]) -> int:
    """``gnbverify run``: verify, write the report, print the verdict table."""
    from pathlib import Path

    from .cpus import default_workers
    from .execution.backends import parse_cluster
    from .execution.harness import RunConfig, execute, parse_shard, prepare
    from .reports import write_report

    workers = default_workers() if args.workers is None else args.workers
    if workers < 1:
        raise _UsageError("--workers must be at least 1")
    if args.max_tries < 1:
        raise _UsageError("--max-tries must be at least 1")
    if args.case_timeout is not None and not args.case_timeout > 0:
        raise _UsageError("--case-timeout must be a positive number of seconds")
    if args.cluster is not None and args.scheduler is not None:
        raise _UsageError("give --cluster or --scheduler, not both")
    if args.cluster is not None:
        parse_cluster(args.cluster)
    if args.case is not None and args.shard is not None:
        raise _UsageError("--case runs one case: it cannot be sharded")
    resume = None
    if args.resume is not None:
        resume = str(Path(args.resume or Path(args.out) / "latest").resolve())
    cfg = RunConfig(tuple(args.paths), tuple(args.scenarios or ["scenarios"]), args.out, args.profile,
                    tuple(args.only), args.case, args.seed, workers, args.strict, args.quiet,
                    ("gnbverify", *argv), shard=parse_shard(args.shard) if args.shard else None, resume=resume,
                    cluster=args.cluster, scheduler=args.scheduler, case_timeout=args.case_timeout,
                    max_tries=args.max_tries, keep_timeseries=args.keep_timeseries)
    plan = prepare(cfg)
    if args.baseline is not None:
        from .reports.compare import load_results

        load_results(args.baseline)  # a missing baseline is found before anything runs
    previous = signal.signal(signal.SIGTERM, _sigterm_interrupts)
    try:
        data = execute(cfg, plan)
    finally:
        signal.signal(signal.SIGTERM, previous)
    write_report(data)
    _summary(data, args.quiet, args.case)
    if data.sensitivity is not None and not args.quiet:
        print(data.sensitivity.text())
    if args.baseline is not None and data.complete:
        from .reports.compare import compare_runs, summary_lines, write_comparison

        comparison = compare_runs(args.baseline, data.folder)
        write_comparison(comparison, data.folder)
        for line in summary_lines(comparison)[(-1 if args.quiet else 0):]:
            print(line)
        return comparison["exit_code"]
    return data.exit_code


def cmd_compare(args: argparse.Namespace) -> int:
    """``gnbverify compare``: run B against run A; exit 1 when a shall got worse."""
    from pathlib import Path

    from .reports.compare import compare_runs, summary_lines, write_comparison

    comparison = compare_runs(args.run_a, args.run_b)
    out = args.out or Path("reports") / "compare" / f"{comparison['a']['run_id']}_vs_{comparison['b']['run_id']}"
    files = write_comparison(comparison, out)
    for line in summary_lines(comparison)[(-1 if args.quiet else 0):]:
        print(line)
    print(f"comparison: {files[1]}", file=sys.stderr)
    return comparison["exit_code"]


def cmd_checks(args: argparse.Namespace) -> int:
    """``gnbverify checks``: the registered check kinds."""
    from .checks.catalog import markdown_table, text_listing

    print(markdown_table() if args.markdown else text_listing(), end="\n" if args.markdown else "")
    return EXIT_OK


def cmd_merge(args: argparse.Namespace, argv: list[str]) -> int:
    """``gnbverify merge``: the shards' run folders into one run folder and report."""
    from .execution.harness import merge
    from .reports import write_report

    data = merge(args.run_dirs, out=args.out, strict=args.strict, command=("gnbverify", *argv))
    write_report(data)
    _summary(data, args.quiet)
    if data.sensitivity is not None and not args.quiet:
        print(data.sensitivity.text())
    return data.exit_code


def cmd_validate(args: argparse.Namespace) -> int:
    """``gnbverify validate``: load everything and expand every case of both profiles."""
    from .checks.assumptions import register_files
    from .config.sweep import PROFILES
    from .execution.harness import RunConfig, prepare

    counts = {}
    why = "its epochs come from the long-term orbit, propagated when it runs"
    for profile in PROFILES:
        plan = prepare(RunConfig(tuple(args.paths), tuple(args.scenarios or ["scenarios"]), profile=profile),
                       lifetime=False, left_out_reason=why)
        counts[profile] = plan.expand_all()
    print(f"OK: {len(plan.requirements)} requirements, {len(plan.calls)} scenarios, "
          f"{counts['quick']} quick / {counts['full']} full cases")
    if plan.left_out:  # lifetime requirements: configuration checked, epochs not expanded
        print(f"OK: {', '.join(plan.left_out)} checked; {why} (not counted above)")
    if register_files(args.paths):  # the assumption register, and every case of every variant
        sens = prepare(RunConfig(tuple(args.paths), tuple(args.scenarios or ["scenarios"]), profile="sensitivity"))
        print(f"OK: {len(sens.sensitivity.assumptions)} assumptions, {len(sens.sensitivity.variants)} variants, "
              f"{sens.expand_all()} sensitivity cases")
    return EXIT_OK


def cmd_list(args: argparse.Namespace) -> int:
    """``gnbverify list``: one line per requirement."""
    from .execution.harness import load_configuration
    from .execution.plan import case_count, grid_points, mc_cases

    requirements, sources = load_configuration(args.paths, args.scenarios or ["scenarios"])
    for r in requirements:
        c = r.cfg
        parent = f"  parent={','.join(r.parents)}" if r.parents else ""
        if r.by_evidence:
            found, what = r.evidence_status()
            print(f"{c.id:<14} {c.level:<6} {c.method} evidence {'found' if found else 'MISSING'}: {what}{parent}")
            continue
        if not r.active:
            print(f"{c.id:<14} {c.level:<6} {c.status:<8} {c.text}{parent}")
            continue
        if r.check.aggregate:  # per epoch, the epochs' count known once the life is propagated
            per = {p: sum(min(r.params.cases(p), mc_cases(sources[s].scenario, p)) * len(grid_points(sources[s].scenario))
                          for s in c.scenarios) for p in ("quick", "full")}
            n = {p: f"{per[p]} per epoch" for p in per}
        else:
            n = {p: sum(case_count(sources[s].scenario, p) for s in c.scenarios) for p in ("quick", "full")}
        crit = "" if c.criterion is None else f" P={c.criterion.probability:g} C={c.criterion.confidence:g}"
        params = " ".join(f"{k}={_yaml_value(v)}" for k, v in c.params.items())
        print(f"{c.id:<14} {c.level:<6} {c.check}({params}) {r.check.compare} {c.threshold}{crit}  "
              f"scenarios={','.join(c.scenarios)}  cases quick/full={n['quick']}/{n['full']}{parent}")
    return EXIT_OK


def _yaml_value(v) -> str:
    """A parameter value as the YAML wrote it (lists in brackets)."""
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(map(_yaml_value, v)) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return exit_codes.USAGE
    from .config.errors import ConfigError
    from .reports.files import OutputError

    try:
        if args.command == "run":
            return cmd_run(args, argv)
        if args.command == "merge":
            return cmd_merge(args, argv)
        if args.command == "compare":
            return cmd_compare(args)
        if args.command == "checks":
            return cmd_checks(args)
        if args.command == "validate":
            return cmd_validate(args)
        if args.command == "simulate":
            return simulation_command.run(args)
        if args.command == "lifetime":
            return lifetime_command.run(args)
        return cmd_list(args)
    except ConfigError as exc:
        for error in exc.errors:  # every configuration error, one per line
            print(f"gnbverify: error: {error}", file=sys.stderr)
        return exit_codes.USAGE
    except (_UsageError, OutputError) as exc:
        print(f"gnbverify: error: {exc}", file=sys.stderr)
        return exit_codes.USAGE
    except KeyboardInterrupt:
        print("gnbverify: interrupted", file=sys.stderr)
        return exit_codes.INTERRUPTED
    except Exception:
        traceback.print_exc()
        print(f"gnbverify: internal error: {exit_codes.REPORT_BUGS}", file=sys.stderr)
        return exit_codes.INTERNAL
