"""``aerotool matrix``: determinant, invertibility, inverse, eigenvalues, rank (notes 5.1).

The matrix text is parsed here (the core gets numbers):

- ``"1 1; 0 1"`` (MATLAB style, optionally in ``[...]``): rows separated by ``;``,
  entries by spaces or commas, so an entry is written without spaces (``cos(30deg)``);
- ``"[[1,1],[0,1]]"`` (nested lists): entries separated by commas.

An entry is a number or a small arithmetic expression: ``+ - * / ^`` (or ``**``),
parentheses, ``sqrt sin cos tan exp log``, ``pi``, ``deg`` (= pi/180, so ``30deg`` is 30
degrees in radians), ``rad`` (= 1) and ``theta`` (the value of ``--theta``, degrees unless a unit is
given), for the rotation matrix of exercise 20: ``"cos(theta) sin(theta); -sin(theta)
cos(theta)" --theta 30``.
"""

from __future__ import annotations

import ast
import math
import re
from collections.abc import Callable
from typing import Annotated, Optional

import typer

from aerotool.cli import options, parsing
from aerotool.core.errors import InputError
from aerotool.core.matrix import analyze_matrix

EXPECTED = 'expected rows like "1 1; 0 1" or "[[1,1],[0,1]]"'
_FUNCTIONS: dict[str, Callable[[float], float]] = {
    "sqrt": math.sqrt, "sin": math.sin, "cos": math.cos, "tan": math.tan, "exp": math.exp, "log": math.log,
}
_UNIT_AFTER_NUMBER = re.compile(r"(\d|\.)\s*(deg|rad)\b")


def _evaluate(node: ast.AST, names: dict[str, float]) -> float:
    """Evaluate a whitelisted arithmetic expression tree (floats only)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        return float(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
        v = _evaluate(node.operand, names)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)):
        a, b = _evaluate(node.left, names), _evaluate(node.right, names)
        if isinstance(node.op, ast.Add):
            return a + b
        if isinstance(node.op, ast.Sub):
            return a - b
        if isinstance(node.op, ast.Mult):
            return a * b
        if isinstance(node.op, ast.Div):
            return a / b
        return float(a**b)
    if isinstance(node, ast.Name):
        if node.id in names:
            return names[node.id]
        if node.id == "theta":
            raise ValueError("theta is used but --theta is not given")
        raise ValueError(f"unknown name {node.id!r}")
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS
            and len(node.args) == 1 and not node.keywords):
        return _FUNCTIONS[node.func.id](_evaluate(node.args[0], names))
    raise ValueError("not a number")


def entry_value(text: str, names: dict[str, float]) -> float:
    """One entry: a number or an expression (see the module docstring)."""
    source = _UNIT_AFTER_NUMBER.sub(r"\1*\2", text.strip()).replace("^", "**")
    try:
        tree = ast.parse(source, mode="eval")
        value = _evaluate(tree.body, names)
    except ValueError as exc:
        why = str(exc) if "theta" in str(exc) or "unknown name" in str(exc) else "not a number"
        raise InputError(f"matrix: entry {text.strip()!r}: {why}; expected numbers or expressions such as "
                         "0.5, -2, 1/3, sqrt(2), cos(30deg), sin(theta) with --theta") from None
    except (SyntaxError, ZeroDivisionError, OverflowError, TypeError, RecursionError, MemoryError):
        raise InputError(f"matrix: entry {text.strip()!r} is not a number; expected numbers or expressions "
                         "such as 0.5, -2, 1/3, sqrt(2), cos(30deg)") from None
    if not math.isfinite(value):
        raise InputError(f"matrix: entry {text.strip()!r} is not finite")
    return value


def _split_top(text: str, separators: str) -> list[str]:
    """Split at any of `separators` outside parentheses."""
    parts: list[str] = []
    current: list[str] = []
    depth = 0
    for ch in text:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        if depth == 0 and ch in separators:
            parts.append("".join(current))
            current = []
        else:
            current.append(ch)
    parts.append("".join(current))
    return parts


def _nested_rows(text: str) -> list[list[str]]:
    """``[[a, b], [c, d]]`` into entry texts, checking the brackets."""
    inner = text.strip()
    if not (inner.startswith("[") and inner.endswith("]")):
        raise InputError(f"matrix: unbalanced brackets in {text!r}; {EXPECTED}")
    inner = inner[1:-1].strip()
    rows = []
    for m in re.finditer(r"\[([^\[\]]*)\]|([^\s,])", inner):
        if m.group(2) is not None:
            raise InputError(f"matrix: {text!r}: in the [[...],[...]] form every row is in brackets; {EXPECTED}")
        rows.append([e for e in _split_top(m.group(1), ",")])
    if not rows:
        raise InputError(f"matrix: no rows in {text!r}; {EXPECTED}")
    return rows


def parse_matrix(text: str, theta_rad: float | None = None) -> list[list[float]]:
    """The matrix written on the command line, as rows of floats.

    Raises
    ------
    InputError
        Empty text, an empty row, rows of different lengths, an entry that is not a number
        or expression, unbalanced brackets.
    """
    s = text.strip()
    if not s or s in ("[]", "[[]]"):
        raise InputError(f"matrix: empty; {EXPECTED}")
    if s.count("[") != s.count("]") or s.count("(") != s.count(")"):
        raise InputError(f"matrix: unbalanced brackets or parentheses in {text!r}; {EXPECTED}")
    if s.startswith("[["):
        rows = _nested_rows(s)
    else:
        if s.startswith("[") and s.endswith("]"):
            s = s[1:-1]
        if "[" in s or "]" in s:
            raise InputError(f"matrix: unexpected bracket in {text!r}; {EXPECTED}")
        rows = [[e for e in _split_top(r.strip(), " \t,") if e.strip()] for r in _split_top(s, ";")]
        if rows and not rows[-1] and len(rows) > 1:
            rows = rows[:-1]  # a trailing ';'
    for i, row in enumerate(rows, start=1):
        if not row or any(not e.strip() for e in row):
            raise InputError(f"matrix: row {i} is empty or has an empty entry; {EXPECTED}")
    lengths = [len(r) for r in rows]
    for i, n in enumerate(lengths[1:], start=2):
        if n != lengths[0]:
            raise InputError(f"matrix: row {i} has {n} entries but row 1 has {lengths[0]}; "
                             "expected the same number of entries in every row")
    names = {"pi": math.pi, "deg": math.pi / 180.0, "rad": 1.0}
    if theta_rad is not None:
        names["theta"] = theta_rad
    return [[entry_value(e, names) for e in row] for row in rows]


def matrix(
    text: Annotated[str, typer.Argument(metavar="MATRIX", help='The matrix: "1 1; 0 1" or "[[1,1],[0,1]]".',
                                        show_default=False)],
    theta: Annotated[Optional[str], typer.Option(
        "--theta", metavar="ANGLE", help="Value of the name theta in the entries, deg unless a unit is given.")] = None,
    json: options.JsonOpt = False,
) -> None:
    """Determinant, invertibility, inverse, eigenvalues and rank of a matrix (notes 5.1).

    Rows are separated by ';' and entries by spaces or commas, or the matrix is written
    as nested lists; it may start with a minus sign ("-1 0; 0 1"). Entries may be
    expressions: + - * / ^, sqrt sin cos tan exp log, pi, 30deg, 0.5rad, and theta
    set by --theta. Integer matrices are analysed exactly.

    Examples:

        aerotool matrix "1 1; 0 1"

        aerotool matrix "[[0,1],[1,0]]" --json

        aerotool matrix "cos(theta) sin(theta); -sin(theta) cos(theta)" --theta 30
    """
    theta_rad = None if theta is None else parsing.angle_rad("--theta", theta)
    result = analyze_matrix(parse_matrix(text, theta_rad))
    from aerotool.output.linear_view import matrix_record, matrix_tables
    from aerotool.output.render import show

    show(result, json, matrix_record, matrix_tables)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    # a matrix may start with a minus sign: "-1 0; 0 1" is the argument, not an option
    app.command("matrix", context_settings={"ignore_unknown_options": True})(matrix)
