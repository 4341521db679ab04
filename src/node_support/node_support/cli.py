"""Command-line helpers of the workspace's tools (gait_eval, gait_report, bag_info, topic_echo,
oscillator_lab, gait_search, scripts/walk): one-line errors, checked numbers and output
folders. Pure: the standard library only.

A bad option or value prints one line on stderr, ``PROG: error: MESSAGE``, and exits with
status 2 (argparse's convention); no usage block, no traceback.
"""
from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path


class ArgumentParser(argparse.ArgumentParser):
    """argparse.ArgumentParser whose errors are one line, ``PROG: error: ...``, exit 2."""

    def error(self, message):
        self.exit(2, f'{self.prog}: error: {message} (see {self.prog} --help)\n')


def number(low: float = -math.inf, high: float = math.inf, unit: str = '',
           low_open: bool = False):
    """An argparse ``type``: a finite float in [low, high] (or (low, high] with `low_open`;
    `high` inf: any finite value above `low`).

    A bad value is reported by argparse as ``argument --flag: VALUE is not ...; allowed:
    RANGE UNIT`` (one line with :class:`ArgumentParser`).
    """
    if high == math.inf:
        allowed = f"{'>' if low_open else '>='} {low:g}"
    else:
        allowed = f"{'(' if low_open else '['}{low:g}, {high:g}]"
    allowed += f' {unit}' if unit else ''

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'{text!r} is not a number; allowed: '
                                             f'{allowed}') from None
        if not math.isfinite(value) or value < low or value > high \
                or (low_open and value == low):
            raise argparse.ArgumentTypeError(f'{text} is out of range; allowed: {allowed}')
        return value

    parse.__name__ = 'number'
    return parse


def integer(low: int, high: int):
    """An argparse ``type``: an integer in [low, high], reported like :func:`number`'s."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'{text!r} is not an integer; allowed: '
                                             f'[{low}, {high}]') from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f'{text} is out of range; allowed: [{low}, {high}]')
        return value

    parse.__name__ = 'integer'
    return parse


def names(allowed):
    """An argparse ``type``: a comma-separated list of items of `allowed`, returned as a list.

    A bad item is reported as ``argument --flag: 'foo' is not one of a, b``."""
    def parse(text: str) -> list[str]:
        items = [item.strip() for item in text.split(',')]
        for item in items:
            if item not in allowed:
                raise argparse.ArgumentTypeError(f'{item!r} is not one of {", ".join(allowed)}')
        return items

    parse.__name__ = 'names'
    return parse


def unwritable_folder(folder: Path) -> str | None:
    """Why a new file cannot be made in `folder` (for a one-line error), or None if it can.

    Probed by making a temporary file there, before a long run rather than after it."""
    folder = Path(folder)
    if not folder.is_dir():
        return f'{folder} is not a folder'
    try:
        tempfile.TemporaryFile(dir=folder).close()
    except OSError as exc:
        return f'cannot write in {folder}: {exc.strerror}'
    return None
