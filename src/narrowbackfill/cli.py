"""The engineers' command line (docs/calculator.md):

    narrowbackfill solve --H 8.5 --b 3 --gamma 18 --phi 30 --delta 20 [--method all] [--json | --csv]
    narrowbackfill solve --batch cases.csv --method all --csv --output results.csv [--skip-bad]
    narrowbackfill check [--paper config/paper.yaml]
    narrowbackfill --version

`python -m narrowbackfill` is the same command. Exit codes: 0 done; 1 a strict check failed
(check); 2 input refused, nothing written; 3 --skip-bad wrote the good rows and skipped the bad.
"""

from __future__ import annotations

import argparse
import csv
import difflib
import io
import json
import math
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np

from narrowbackfill import __version__
from narrowbackfill.io import write_text
from narrowbackfill.theory.methods import METHODS, get_method
from narrowbackfill.theory.parameters import check_range, describe_range

EXIT_OK, EXIT_CHECK_FAILED, EXIT_REFUSED, EXIT_SKIPPED = 0, 1, 2, 3

#: Every method side by side.
ALL = "all"

#: The repository's published values; the package is used in place from src/, two levels below.
PAPER = Path(__file__).resolve().parents[2] / "config" / "paper.yaml"


class Input(NamedTuple):
    name: str  # the flag (--H) and the theory's parameter name
    column: str  # the batch column and the output key: the name with its unit, as the workflow's CSVs
    unit: str
    help: str


INPUTS = (
    Input("H", "H_m", "m", "wall (fill) height, m"),
    Input("b", "b_m", "m", "backfill width, m"),
    Input("gamma", "gamma_kN_m3", "kN/m3", "unit weight, kN/m3"),
    Input("phi", "phi_deg", "deg", "soil friction angle, deg"),
    Input("delta", "delta_deg", "deg", "wall friction angle, deg"),
    Input("q", "q_kPa", "kPa", "surcharge on the fill, kPa (default 0)"),
)
#: q may be left out (no surcharge); the others have no default an engineer would want.
OPTIONAL_INPUTS = {"q": 0.0}


class Output(NamedTuple):
    field: str  # the field of theory.analytic.EarthPressure
    key: str  # the JSON and CSV key, with its unit
    unit: str  # the unit as the text table prints it


OUTPUTS = (
    Output("K", "K", "-"),
    Output("theta_deg", "theta_deg", "deg"),
    Output("b0", "b0", "-"),
    Output("h", "h_m", "m"),
    Output("E_h", "E_h_kN_per_m", "kN/m"),
    Output("M", "M_kN_m_per_m", "kN m/m"),
    Output("h0", "h0_m", "m"),
    Output("h0_over_H", "h0_over_H", "-"),
)

#: Batch columns besides the inputs: the method of that row, and a free label echoed to the output.
METHOD_COLUMN, LABEL_COLUMN = "method", "case"
REQUIRED_COLUMNS = tuple(item.column for item in INPUTS if item.name not in OPTIONAL_INPUTS)
OPTIONAL_COLUMNS = tuple(item.column for item in INPUTS if item.name in OPTIONAL_INPUTS) + (METHOD_COLUMN, LABEL_COLUMN)


class Refused(Exception):
    """Input refused as a whole (an unreadable file, a wrong header): nothing is written."""


class Problem(NamedTuple):
    row: int | None  # the batch's data row (None for the flags)
    text: str  # 'row 3 (line 4): phi_deg = 95 is outside the allowed range (0, 90) deg'


class Case(NamedTuple):
    values: dict  # parameter name -> float
    method: str  # a name of METHODS or ALL
    where: str  # how an error names it: '' for the flags, 'row 3 (line 4)' for a batch row
    row: int | None  # 1-based data row of a batch (the header not counted)
    label: str | None


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="narrowbackfill",
        description="Active earth pressure on a retaining wall with a narrow backfill (Yang & Deng 2019).",
        epilog="Exit codes: 0 done, 1 a strict check failed, 2 input refused (nothing written), "
        "3 --skip-bad skipped rows. See docs/calculator.md.",
    )
    parser.add_argument("--version", action="version", version=f"narrowbackfill {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    _add_solve(commands)
    check = commands.add_parser("check", help="the analytical regression checks of the published values, in seconds")
    check.add_argument("--paper", type=Path, default=PAPER, help=f"published values and tolerances (default {PAPER})")
    return parser


def _add_solve(commands) -> None:
    solve = commands.add_parser(
        "solve",
        help="resultant, its height and the profile on the wall, for one case or a batch",
        description="One case from the flags, or one case per row of a CSV file (--batch).",
    )
    for item in INPUTS:
        # Not required by argparse: a batch takes them from its file (checked in _check_arguments).
        solve.add_argument(f"--{item.name}", type=float, help=item.help)
    solve.add_argument(
        "--method",
        choices=[*sorted(METHODS), ALL],
        default="paper",
        help="earth-pressure method, or all of them side by side (default: paper)",
    )
    solve.add_argument(
        "--profile", type=int, metavar="N", default=0, help="also give sigma_x at N equally spaced depths from 0 to H"
    )
    solve.add_argument(
        "--batch",
        type=Path,
        metavar="FILE.csv",
        help=f"one case per row, columns {', '.join(REQUIRED_COLUMNS)} and optionally {', '.join(OPTIONAL_COLUMNS)}",
    )
    formats = solve.add_mutually_exclusive_group()
    formats.add_argument("--json", action="store_true", help="JSON: an object (one case, one method) or a list")
    formats.add_argument("--csv", action="store_true", help="CSV, one row per case and method (default of --batch)")
    solve.add_argument("--output", type=Path, metavar="FILE", help="write there (atomically) instead of stdout")
    solve.add_argument("--skip-bad", action="store_true", help="write a batch's good rows, list the bad (exit 3)")


def _check_arguments(parser, args) -> None:
    given = [f"--{item.name}" for item in INPUTS if getattr(args, item.name) is not None]
    if args.batch is not None:
        if given:
            parser.error(f"--batch takes the cases from its file: leave out {' '.join(given)}")
        if args.profile:
            parser.error("--profile gives one case's profile: leave it out of --batch")
    else:
        required = [f"--{item.name}" for item in INPUTS if item.name not in OPTIONAL_INPUTS]
        missing = [flag for flag in required if flag not in given]
        if missing:
            parser.error(f"the following arguments are required without --batch: {', '.join(missing)}")
        if args.skip_bad:
            parser.error("--skip-bad applies to --batch")
    if args.profile and args.csv:
        parser.error("--profile does not fit one CSV row per case: use --json or the table")


# --- Validation: every bad value of a case, each named with its key, value and allowed range ---


def _validate(raw: dict, key_of) -> tuple[dict, list[str]]:
    """Parse and range-check one case's values (raw: parameter name -> text or float); returns the
    values and the problems, all of them, so that a refused row is fixed in one go. key_of names a
    parameter as the user typed it (the flag or the column)."""
    values, problems = {}, []
    for item in INPUTS:
        key = key_of(item)
        text = raw.get(item.name)
        try:
            value = float(text)
        except (TypeError, ValueError):
            what = "is empty" if str(text).strip() == "" else f"= {text!r} is not a number"
            problems.append(f"{key} {what} (allowed range {describe_range(item.name)})")
            continue
        # delta's range ends at phi: checked against the row's phi once that is valid.
        phi = values.get("phi") if item.name == "delta" else None
        try:
            values[item.name] = float(check_range(item.name, value, phi=phi))
        except ValueError as error:
            message = str(error)
            # check_range names the parameter (delta = 35 ...); the user knows it by key.
            if message.startswith(f"{item.name} = "):
                message = f"{key} = " + message[len(item.name) + 3 :]
            problems.append(message)
    return values, problems


def _case_from_flags(args) -> Case:
    raw = {item.name: getattr(args, item.name) for item in INPUTS}
    raw["q"] = OPTIONAL_INPUTS["q"] if raw["q"] is None else raw["q"]
    values, problems = _validate(raw, key_of=lambda item: item.name)
    if problems:
        raise Refused("; ".join(problems))
    return Case(values, args.method, "", None, None)


# --- Batch input ---


def _check_header(header: list[str], source: str) -> None:
    known = REQUIRED_COLUMNS + OPTIONAL_COLUMNS
    problems = []
    for name in sorted({name for name in header if header.count(name) > 1}):
        problems.append(f"column {name!r} is given twice")
    for name in header:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=1, cutoff=0.5)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            problems.append(f"column {name!r} is not known{hint}")
    for name in REQUIRED_COLUMNS:
        if name not in header:
            problems.append(f"column {name!r} is missing")
    if problems:
        problems.append(f"the columns are {', '.join(REQUIRED_COLUMNS)} and optionally {', '.join(OPTIONAL_COLUMNS)}")
        raise Refused(
            f"{source}: its header is refused, nothing written:" + "".join(f"\n  {line}" for line in problems)
        )


def _case_from_row(record: dict, row: int, line: int, default_method: str) -> tuple[Case | None, list[Problem]]:
    where = f"row {row} (line {line})"
    raw = {item.name: record.get(item.column, OPTIONAL_INPUTS.get(item.name)) for item in INPUTS}
    values, problems = _validate(raw, key_of=lambda item: item.column)
    method = (record.get(METHOD_COLUMN) or "").strip() or default_method
    if method not in METHODS and method != ALL:
        problems.append(f"{METHOD_COLUMN} = {method!r} is not one of {', '.join([*METHODS, ALL])}")
    if problems:
        return None, [Problem(row, f"{where}: {problem}") for problem in problems]
    return Case(values, method, where, row, (record.get(LABEL_COLUMN) or "").strip() or None), []


def read_batch(path: Path, default_method: str) -> tuple[list[Case], list[Problem], int]:
    """The cases of a batch file, the problems of its bad rows, and its number of data rows.
    Rows count from 1 at the first line below the header (blank lines are skipped, not counted);
    the file's line number is given beside the row. Raises Refused for the file as a whole."""
    try:
        # utf-8-sig: a spreadsheet's CSV export often starts with a byte order mark.
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as error:
        raise Refused(f"cannot read {path}: {error}") from None
    reader = csv.reader(io.StringIO(text, newline=""))
    header = next(reader, None)
    if not header or not any(cell.strip() for cell in header):
        raise Refused(f"{path}: the first line must name the columns, e.g. {','.join(REQUIRED_COLUMNS)}")
    header = [name.strip() for name in header]
    _check_header(header, str(path))
    cases, problems, rows = [], [], 0
    for cells in reader:
        if not any(cell.strip() for cell in cells):
            continue
        rows += 1
        if len(cells) != len(header):
            where = f"row {rows} (line {reader.line_num})"
            problems.append(Problem(rows, f"{where}: {len(cells)} cells for the {len(header)} columns of the header"))
            continue
        case, row_problems = _case_from_row(dict(zip(header, cells)), rows, reader.line_num, default_method)
        problems += row_problems
        if case is not None:
            cases.append(case)
    if rows == 0:
        raise Refused(f"{path}: no case below the header")
    return cases, problems, rows


# --- Solving ---


def _number_or_none(value) -> float | None:
    """Undefined fields (b0 of the classic theories, theta of arching) are NaN: null in JSON, empty in CSV."""
    value = float(value)
    return None if math.isnan(value) else value


def solve_case(case: Case, method_name: str, profile: int = 0) -> dict:
    """One output row: where it came from, the method, the inputs and the results, keys with units."""
    method = get_method(method_name)
    parameters = tuple(case.values[item.name] for item in INPUTS)
    result = method.solve(*parameters)
    row = {}
    if case.row is not None:
        row["row"] = case.row
        row[LABEL_COLUMN] = case.label
    row["method"] = method_name
    row |= {item.column: case.values[item.name] for item in INPUTS}
    row |= {item.key: _number_or_none(getattr(result, item.field)) for item in OUTPUTS}
    if profile:
        if profile < 2:
            raise ValueError(f"profile = {profile} is outside the allowed range [2, inf) points")
        z = np.linspace(0.0, case.values["H"], profile)
        row["profile"] = {"z_m": z.tolist(), "sigma_x_kPa": method.lateral_stress(z, *parameters).tolist()}
    return row


def _methods(name: str) -> list[str]:
    return list(METHODS) if name == ALL else [name]


def solve_cases(cases: list[Case], profile: int = 0) -> tuple[list[dict], list[Problem]]:
    """Output rows, case by case and in each case method by method, and the problems of the cases
    the theory refused beyond the range checks (all listed, like the bad rows)."""
    rows, problems = [], []
    for case in cases:
        try:
            rows += [solve_case(case, name, profile) for name in _methods(case.method)]
        except ValueError as error:
            problems.append(Problem(case.row, f"{case.where}: {error}" if case.where else str(error)))
    return rows, problems


# --- Output ---


def _csv_cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        # As narrowbackfill.io.write_csv: full precision, no trailing zeros.
        return f"{value:.15g}"
    return str(value)


def format_csv(rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(rows[0])
    writer.writerows([_csv_cell(row[key]) for key in rows[0]] for row in rows)
    return buffer.getvalue()


def _strict_json(value):
    """JSON has no infinity (b = inf is a backfill without a stable face): written as the string "inf"."""
    if isinstance(value, dict):
        return {key: _strict_json(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_strict_json(item) for item in value]
    if isinstance(value, float) and math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def format_json(rows: list[dict], one_object: bool) -> str:
    return json.dumps(_strict_json(rows[0] if one_object else rows), allow_nan=False) + "\n"


def _number_text(value) -> str:
    return "n/a" if value is None else f"{value:.6g}"


def format_table(rows: list[dict]) -> str:
    """One case for reading: the inputs, then each result with its unit, a column per method."""
    first = rows[0]
    lines = [", ".join(f"{item.name} = {first[item.column]:g} {item.unit}" for item in INPUTS)]
    if len(rows) == 1:
        lines.insert(0, f"method: {first['method']}")
        lines += [f"{item.key:>12} = {_number_text(first[item.key])} {item.unit}" for item in OUTPUTS]
    else:
        lines.append(f"{'':>12}  {'':<6}" + "".join(f"{row['method']:>12}" for row in rows))
        for item in OUTPUTS:
            cells = "".join(f"{_number_text(row[item.key]):>12}" for row in rows)
            lines.append(f"{item.key:>12}  {item.unit:<6}{cells}")
    for row in rows:
        if "profile" in row:
            lines.append(f"profile, {row['method']}:")
            lines.append(f"{'z (m)':>10} {'sigma_x (kPa)':>14}")
            profile = row["profile"]
            lines += [f"{z:>10.4f} {sigma:>14.6g}" for z, sigma in zip(profile["z_m"], profile["sigma_x_kPa"])]
    return "\n".join(lines) + "\n"


def _emit(text: str, output: Path | None) -> None:
    if output is None:
        sys.stdout.write(text)
    else:
        # Temporary file then rename: a failed or interrupted run leaves no partial file.
        write_text(text, output)


def _solve_one(args) -> int:
    rows, problems = solve_cases([_case_from_flags(args)], args.profile)
    if problems:
        raise Refused("; ".join(problem.text for problem in problems))
    if args.json:
        text = format_json(rows, one_object=args.method != ALL)
    elif args.csv:
        text = format_csv(rows)
    else:
        text = format_table(rows)
    _emit(text, args.output)
    return EXIT_OK


def _solve_batch(args) -> int:
    cases, problems, count = read_batch(args.batch, args.method)
    rows, solve_problems = solve_cases(cases)
    # Row order, each row's problems in column order (sorted is stable).
    problems = sorted(problems + solve_problems, key=lambda problem: problem.row)
    bad = len({problem.row for problem in problems})
    listed = [problem.text for problem in problems]
    if problems and (not args.skip_bad or not rows):
        what = "nothing written" if rows or not args.skip_bad else "no good row, nothing written"
        _report("error", f"{args.batch}: {bad} of {count} rows refused, {what}:", listed)
        return EXIT_REFUSED
    _emit(format_json(rows, one_object=False) if args.json else format_csv(rows), args.output)
    if problems:
        _report(
            "warning",
            f"{args.batch}: {bad} of {count} rows skipped (--skip-bad), the other {count - bad} written:",
            listed,
        )
        return EXIT_SKIPPED
    return EXIT_OK


def _report(kind: str, title: str, lines: list[str]) -> None:
    print(f"{kind}: {title}", file=sys.stderr)
    for line in lines:
        print(f"  {line}", file=sys.stderr)


# --- The analytical regression checks ---


def format_checks(rows: list[dict]) -> str:
    """Every check, one line each: whether it passed, strict or only reported, the numbers, its name."""
    lines = [
        f"{'result':<7} {'strict':<6} {'reproduced':>12} {'published':>12} {'deviation':>11} {'tolerance':>10}  check"
    ]
    for row in rows:
        result = "pass" if row["passed"] else ("FAIL" if row["strict"] else "outside")
        lines.append(
            f"{result:<7} {'yes' if row['strict'] else 'no':<6} {row['reproduced']:>12.6g} {row['published']:>12.6g} "
            f"{row['deviation']:>+11.3g} {row['tolerance']:>10.3g}  {row['check']}"
        )
    strict = [row for row in rows if row["strict"]]
    reported = [row for row in rows if not row["strict"]]
    lines.append(
        f"{len(rows)} checks: {sum(row['passed'] for row in strict)} of {len(strict)} strict passed; "
        f"{sum(row['passed'] for row in reported)} of {len(reported)} reported within tolerance "
        "(outside: reported, not failed, as in the report)"
    )
    return "\n".join(lines) + "\n"


def check_command(paper: Path) -> int:
    # Imported here: solve should not pay for yaml and the checks' statistics.
    import yaml

    from narrowbackfill.reporting.paper_checks import failed_strict, run_checks

    try:
        checks = yaml.safe_load(paper.read_text())["checks"]
        rows = run_checks(checks)
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as error:
        raise Refused(f"{paper}: cannot run its checks: {error!r}") from None
    sys.stdout.write(format_checks(rows))
    failures = failed_strict(rows)
    if failures:
        _report("error", f"{len(failures)} strict regression check(s) failed ({paper}):", failures)
        return EXIT_CHECK_FAILED
    return EXIT_OK


def main(argv=None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "check":
            return check_command(args.paper)
        _check_arguments(parser, args)
        return _solve_batch(args) if args.batch is not None else _solve_one(args)
    except Refused as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_REFUSED
