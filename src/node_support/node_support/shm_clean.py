"""Remove the Fast DDS shared-memory files of processes that are gone, as `fastdds shm clean`
does (the PyPI wheels have no `fastdds` tool).

Fast DDS's shared-memory transport keeps its segments (`fastrtps_<id>`), its ports
(`fastrtps_port<N>`) and their named semaphores (`sem.fastrtps_port<N>_mutex`) as files in
/dev/shm, next to lock files (`..._el`, `..._sl`) that a live owner holds with flock. A process
that exits normally removes its own; one that is killed leaves them, and they pile up (a session
of tests and benches left 900 of them, 200 MB).

The files of one segment or port (the file, its lock files, its semaphore) are left over when
none of them changed in the last MIN_AGE_S seconds (a participant being created right now may not
hold its lock yet), and
- it has a lock file and none is held: Fast DDS's own test of a live owner, the one `fastdds shm
  clean` makes (a dead writer's segment may still be mapped by a live reader that has not
  noticed yet; unlinking its name takes nothing from that reader);
- or it has none (a port whose listener is gone, a stray semaphore) and no process has any of
  its files open or mapped (/proc/<pid>/fd and /proc/<pid>/maps, of the processes whose entries
  this user can read).
Files this user may not delete are skipped.

    scripts/run node_support shm_clean [--dir /dev/shm] [--dry-run] [--quiet]
"""
from __future__ import annotations

import argparse
import fcntl
import os
import sys
import time
from pathlib import Path

PREFIXES = ('fastrtps_', 'sem.fastrtps_')
LOCK_SUFFIXES = ('_el', '_sl')
MIN_AGE_S = 10.0
"""Files changed more recently than this are kept: their participant may be starting."""


def _fast_dds_files(shm_dir: Path) -> list[Path]:
    try:
        return sorted(p for p in shm_dir.iterdir() if p.name.startswith(PREFIXES))
    except FileNotFoundError:
        return []


def files_in_use(shm_dir: Path) -> set[str]:
    """Names of the files in `shm_dir` that a live process has open or mapped, of the processes
    whose /proc entries this user can read (the others are judged by the locks alone)."""
    prefix = str(shm_dir.resolve()) + '/'
    used: set[str] = set()
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            for fd in (entry / 'fd').iterdir():
                try:
                    target = os.readlink(fd)
                except OSError:
                    continue   # closed meanwhile
                if target.startswith(prefix):
                    used.add(target[len(prefix):].split(' ')[0])
            for line in (entry / 'maps').read_text().splitlines():
                fields = line.split(maxsplit=5)
                path = fields[5] if len(fields) == 6 else ''
                if path.startswith(prefix):
                    used.add(path[len(prefix):].split(' ')[0])
        except (FileNotFoundError, PermissionError):
            continue   # exited meanwhile, or not ours to read
    return used


def _lock_held(path: Path) -> bool:
    """Whether a live process holds a flock on `path` (a lock file we cannot open counts as
    held)."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except FileNotFoundError:
        return False
    except OSError:
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)   # released by the close
    except OSError:
        return True
    finally:
        os.close(fd)
    return False


def _base(name: str) -> str:
    """The segment or port a file belongs to: its name without a lock suffix or 'sem.' and
    '_mutex'."""
    name = name.removeprefix('sem.').removesuffix('_mutex')
    for suffix in LOCK_SUFFIXES:
        if name.endswith(suffix):
            return name[:-len(suffix)]
    return name


def _recent(path: Path, now: float, min_age_s: float) -> bool:
    try:
        return now - path.stat().st_mtime < min_age_s
    except FileNotFoundError:
        return False


def leftover_files(shm_dir: str | os.PathLike = '/dev/shm',
                   min_age_s: float = MIN_AGE_S) -> list[Path]:
    """The Fast DDS files in `shm_dir` whose owners are gone (see the module docstring); files
    changed less than `min_age_s` ago are kept with their segment or port."""
    shm_dir = Path(shm_dir)
    files = _fast_dds_files(shm_dir)
    if not files:
        return []
    used = files_in_use(shm_dir)   # for the groups without a lock file
    now = time.time()
    groups: dict[str, list[Path]] = {}
    for path in files:
        groups.setdefault(_base(path.name), []).append(path)
    leftovers = []
    for members in groups.values():
        if any(_recent(p, now, min_age_s) for p in members):
            continue
        locks = [p for p in members if p.name.endswith(LOCK_SUFFIXES)]
        if locks:
            if any(_lock_held(p) for p in locks):
                continue
        elif any(p.name in used for p in members):
            continue
        leftovers.extend(members)
    return sorted(leftovers)


def remove_leftovers(shm_dir: str | os.PathLike = '/dev/shm') -> tuple[int, int]:
    """Remove leftover_files(shm_dir); returns (files removed, bytes freed). Files this user
    may not remove are skipped."""
    removed = freed = 0
    for path in leftover_files(shm_dir):
        try:
            size = path.stat().st_size
            path.unlink()
        except (FileNotFoundError, PermissionError):
            continue
        removed += 1
        freed += size
    return removed, freed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog='shm_clean', description='remove the Fast DDS shared-memory files of processes '
        'that are gone (what `fastdds shm clean` does)')
    parser.add_argument('--dir', default='/dev/shm', help='where the files are (/dev/shm)')
    parser.add_argument('--dry-run', action='store_true', help='list them, remove nothing')
    parser.add_argument('--quiet', action='store_true', help='say nothing when it removed none')
    args = parser.parse_args(argv)
    if args.dry_run:
        for path in leftover_files(args.dir):
            print(path)
        return 0
    removed, freed = remove_leftovers(args.dir)
    if removed or not args.quiet:
        print(f'shm_clean: removed {removed} Fast DDS files of processes that are gone '
              f'({freed / 1e6:.1f} MB) from {args.dir}', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
