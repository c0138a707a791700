"""Command line: python -m narrowbackfill solve --H 8.5 --b 3 --gamma 18 --phi 30 --delta 20."""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from narrowbackfill.theory.methods import METHODS, get_method

_KEYS = ("K", "theta_deg", "b0", "h", "E_h", "M", "h0", "h0_over_H")
_UNITS = {"K": "-", "theta_deg": "deg", "b0": "-", "h": "m", "E_h": "kN/m", "M": "kN m/m", "h0": "m", "h0_over_H": "-"}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m narrowbackfill", description="Active earth pressure with a narrow backfill."
    )
    commands = parser.add_subparsers(dest="command", required=True)
    solve = commands.add_parser("solve", help="resultant, its height and the profile on the wall")
    solve.add_argument("--H", type=float, required=True, help="wall (fill) height, m")
    solve.add_argument("--b", type=float, required=True, help="backfill width, m")
    solve.add_argument("--gamma", type=float, required=True, help="unit weight, kN/m3")
    solve.add_argument("--phi", type=float, required=True, help="soil friction angle, deg")
    solve.add_argument("--delta", type=float, required=True, help="wall friction angle, deg")
    solve.add_argument("--q", type=float, default=0.0, help="surcharge on the fill, kPa (default 0)")
    solve.add_argument(
        "--method", choices=sorted(METHODS), default="paper", help="earth-pressure method (default: paper)"
    )
    solve.add_argument(
        "--profile", type=int, metavar="N", default=0, help="also give sigma_x at N equally spaced depths from 0 to H"
    )
    solve.add_argument("--json", action="store_true", help="print one JSON object")
    return parser


def _finite_or_none(value: float):
    return None if math.isnan(value) else value


def solve_command(args) -> dict:
    method = get_method(args.method)
    parameters = (args.H, args.b, args.gamma, args.phi, args.delta, args.q)
    result = method.solve(*parameters)
    output = {key: _finite_or_none(float(getattr(result, key))) for key in _KEYS}
    if args.profile:
        if args.profile < 2:
            raise ValueError(f"profile = {args.profile} is outside the allowed range [2, inf) points")
        z = np.linspace(0.0, args.H, args.profile)
        output["profile"] = {"z": z.tolist(), "sigma_x": method.lateral_stress(z, *parameters).tolist()}
    return output


def _print_table(output: dict, method: str) -> None:
    print(f"method: {method}")
    for key in _KEYS:
        value = output[key]
        print(f"{key:>10} = {'n/a' if value is None else f'{value:.6g}'} {_UNITS[key]}")
    if "profile" in output:
        print(f"{'z (m)':>10} {'sigma_x (kPa)':>14}")
        for z, sigma in zip(output["profile"]["z"], output["profile"]["sigma_x"]):
            print(f"{z:>10.4f} {sigma:>14.6g}")


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        output = solve_command(args)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(output))
    else:
        _print_table(output, args.method)
    return 0
