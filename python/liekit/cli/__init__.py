"""The ``liekit`` command: ``liekit tour``, ``liekit convert``, ``liekit eval`` and
``liekit pgo``.

``liekit tour`` walks through the tutorial '3D rotation and Lie group' (from the
MathematicalRobotics tutorial) on live numbers. ``liekit convert`` turns one
rotation or pose (rigid motion, SE(3)), or a file of them, from any
representation into the others::

    liekit convert euler xyz 10 20 30 --degrees
    liekit convert quat 0 0 0.3826834 0.9238795 --to matrix
    liekit convert quat --file rots.txt --to rotvec > rotvecs.csv
    liekit convert euler ZYX --file - --degrees < angles.txt
    liekit convert pose 1 2 3 0 0 0.3826834 0.9238795 --to matrix4
    liekit convert matrix4 --file poses.csv --to pose --to euler:ZYX
    liekit eval ape ref.tum est.tum --align --save-results ape.json --plot ape.png
    liekit pgo intel.g2o --out intel-opt.g2o --solver lm --plot intel.png

Errors in the input print one line, ``liekit: error: <message>``, on stderr and
exit with status 2 (an output that cannot be written, e.g. to a full disk: status
1). :func:`main` takes ``argv`` and returns the exit status, so it can be called
in-process.

The modules: :mod:`._parse` (argument parsing, :class:`CliError`), :mod:`._reprs`
(the table of representations, one record each), :mod:`._convert`,
:mod:`._tour` and :mod:`._eval` (the three commands).
"""

from __future__ import annotations

import os
import sys

from ._convert import convert
from ._eval import evaluate
from ._parse import CliError, build_parser, one_line, protect_negative_numbers
from ._pgo import add_pgo_parser, pgo
from ._tour import tour

__all__ = ["main", "build_parser", "convert", "evaluate", "tour", "CliError"]


def main(argv=None) -> int:
    """Entry point of the ``liekit`` command; returns the exit status.

    ``argv`` defaults to ``sys.argv[1:]``. Help and ``--version`` return 0; bad
    arguments or input print ``liekit: error: <message>`` on stderr and return 2;
    an output that cannot be written (a full disk) prints ``liekit: error: cannot
    write the output: <reason>`` and returns 1; a closed pipe (``liekit ... | head``)
    returns 141 quietly, as a process killed by SIGPIPE would.
    """
    try:
        status = _run(list(sys.argv[1:] if argv is None else argv))
        sys.stdout.flush()  # a write error of buffered output surfaces here, not at exit
        return status
    except BrokenPipeError:  # e.g. `liekit convert ... | head`
        _discard_stdout()
        return 141
    except OSError as e:  # a write error (reading errors are CliErrors): e.g. a full disk
        _discard_stdout()
        reason = one_line(e.strerror or e)
        sys.stderr.write(f"liekit: error: cannot write the output: {reason}\n")
        return 1


def _run(argv: list[str]) -> int:
    """Parses ``argv`` and runs the command; bad arguments or input are reported here."""
    parser, commands = build_parser()
    commands["pgo"] = add_pgo_parser(parser)
    try:
        if argv and argv[0] in commands:
            args = commands[argv[0]].parse_intermixed_args(protect_negative_numbers(argv[1:]))
        else:
            args = parser.parse_args(argv)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else 2
    try:
        if args.command == "tour":
            return tour()
        if args.command == "eval":
            return evaluate(args)
        if args.command == "pgo":
            return pgo(args)
        return convert(args)
    except CliError as e:
        sys.stderr.write(f"liekit: error: {one_line(e)}\n")
        return 2
    except (ValueError, TypeError) as e:  # anything liekit rejects that slipped through
        sys.stderr.write(f"liekit: error: {one_line(e)}\n")
        return 2


def _discard_stdout() -> None:
    """Points the file descriptor of stdout at the null device, so that the output still
    buffered is dropped when the interpreter flushes it at exit, instead of failing
    again there with a second message ("Exception ignored ...")."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass
