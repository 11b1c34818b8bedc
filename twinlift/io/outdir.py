"""A results folder, written as a transaction: locked, staged beside it, swapped in.

    with OutputFolder("results/x", overwrite=True) as out:
        out.path("timeseries.csv")          # a file in the staging folder
        ...
        out.commit(["timeseries.csv", ...])  # move the new files in; summary.json last

Guarantees (README "Robustness"):
- the folder is locked while a run writes to it (an advisory fcntl lock on a file beside
  it, which the kernel releases when the process ends, even by SIGKILL): a second run is
  refused with a one-line message naming the process that holds it;
- new results are written into a hidden staging folder beside the final one; the old
  results stay untouched until the new ones are complete; a run that stops before commit
  (bad input, failed trim, interrupt, a crash) leaves the old results as they were;
- commit removes the old summary.json first and moves the new summary.json in last, so a
  folder never holds a summary.json whose files are not all there;
- twinlift never removes a file it did not write: it records the files it writes (with
  their sha256) in .twinlift-files.json; an overwrite removes old files of that record
  only if they are unchanged, and never touches anything else;
- the staging folders and locks of killed runs are recognised (their process is gone) and
  removed by the next run into the same folder.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import re
import shutil
import time
from pathlib import Path

from ..errors import ConfigError, OutputError
from .results import os_cause

RECORD = ".twinlift-files.json"
SUMMARY = "summary.json"


def file_sha256(path: Path) -> str:
    """sha256 of a file's bytes (hex), read in 1-MB blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _start_time(pid: int) -> str | None:
    """The process's start time (clock ticks since boot), to tell it from a reused PID."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError):
        return None


def _result_name(name: str) -> bool:
    """True for the names twinlift gives the files of a results folder."""
    return name in ("timeseries.csv", "timeseries.parquet", "trim.json", "summary.json", "view.html") or (
        name.startswith("fig") and name.endswith((".png", ".pdf", ".svg")))


def _alive(owner: dict) -> bool:
    pid = owner.get("pid")
    if not isinstance(pid, int):
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    started = _start_time(pid)
    return started is None or started == owner.get("started")


def _owner() -> dict:
    import sys
    cmd = " ".join(os.path.basename(a) if i == 0 else a for i, a in enumerate(sys.argv))
    return {"pid": os.getpid(), "started": _start_time(os.getpid()), "command": cmd[:200],
            "time": time.strftime("%Y-%m-%d %H:%M:%S")}


def normalize(folder) -> Path:
    """The folder as an absolute, normalized path (so "a/../b" never creates "a")."""
    return Path(os.path.normpath(os.path.abspath(os.fspath(folder))))


def is_results_folder(folder) -> bool:
    """Whether folder holds a record of twinlift's files (a run's results)."""
    return (Path(folder) / RECORD).is_file()


def _existing_parent(p: Path) -> Path:
    """The nearest existing folder at or above p (for the file system's limits)."""
    for q in (p, *p.parents):
        try:
            if q.is_dir():
                return q
        except OSError:
            continue
    return Path("/")


class OutputFolder:
    """One run's access to a results folder (see the module docstring)."""

    def __init__(self, folder, overwrite: bool = False, given_as: str | None = None):
        self.given = str(folder)
        self.final = normalize(folder)
        self.overwrite = overwrite
        self.what = given_as or "output folder"
        self.stage: Path | None = None
        self._lock_fd = None
        self._lock_path = self.final.parent / f".{self.final.name}.twinlift-lock"
        self._created_parents: list[Path] = []
        self.committed: list[str] = []

    # ------------------------------------------------------------ set-up
    def _check_name_length(self) -> None:
        """ConfigError (one line) when the folder's name, or that of its staging folder
        .NAME.partial-PID beside it, is longer than the file system allows (issue 27 item
        15: a 300-character name ended in an internal error)."""
        try:
            limit = os.pathconf(_existing_parent(self.final.parent), "PC_NAME_MAX")
        except (OSError, ValueError):
            limit = 255                                  # POSIX NAME_MAX of ext4, xfs, tmpfs
        n = len(os.fsencode(self.final.name))
        # the longer of .NAME.partial-PID (a PID of up to 7 digits: Linux's pid_max is at most
        # 4,194,304) and .NAME.twinlift-lock, so the limit does not depend on this process's PID
        extra = max(len("..partial-") + max(7, len(str(os.getpid()))), len(os.fsencode(self._lock_path.name)) - n)
        if n + extra > limit:
            name = self.final.name
            shown = name if len(name) <= 40 else name[:20] + "..." + name[-10:]
            raise ConfigError(f"{self.what} {shown}: a folder name of {n} bytes; this file system allows "
                              f"{limit} and twinlift needs {extra} more for the staging folder beside it "
                              f"(.NAME.partial-PID): choose a name of at most {limit - extra} bytes")

    def __enter__(self) -> "OutputFolder":
        final = self.final
        self._check_name_length()
        if final.exists() and not final.is_dir():
            raise ConfigError(f"{self.what} {self.given}: exists and is not a folder")
        if final.is_dir() and not self.overwrite and any(final.iterdir()):
            raise ConfigError(f"{self.what} {self.given} exists and is not empty; use --overwrite "
                              "to replace twinlift's files in it or --out to choose another")
        try:
            self._make_parents(final.parent)
            self._lock()
            self._clear_leftovers()
            self.stage = final.parent / f".{final.name}.partial-{os.getpid()}"
            if self.stage.exists():
                shutil.rmtree(self.stage)
            self.stage.mkdir()
            (self.stage / ".owner.json").write_text(json.dumps(_owner()))
        except OutputError:  # already one line about this folder (OutputError is an OSError)
            self.__exit__(None, None, None)
            raise
        except OSError as exc:
            self.__exit__(None, None, None)
            raise OutputError(f"{self.what} {self.given}: cannot prepare it ({os_cause(exc)})") from None
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _make_parents(self, parent: Path) -> None:
        missing = []
        p = parent
        while not p.exists():
            missing.append(p)
            p = p.parent
        for m in reversed(missing):
            m.mkdir()
            self._created_parents.append(m)

    def _lock(self) -> None:
        import fcntl  # POSIX (Linux, macOS): twinlift runs there only (README)
        for _ in range(20):
            fd = os.open(self._lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                os.close(fd)
                if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise
                self._refuse()
            try:  # the lock file may have been removed by its last holder meanwhile
                same = os.fstat(fd).st_ino == os.stat(self._lock_path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        else:
            raise OSError(errno.EAGAIN, "the lock file keeps changing")
        os.ftruncate(fd, 0)
        os.write(fd, json.dumps(_owner()).encode())
        self._lock_fd = fd

    def _refuse(self) -> None:
        """The folder is locked: a one-line error naming the process that holds it."""
        try:
            owner = json.loads(self._lock_path.read_text() or "{}")
        except (OSError, ValueError):
            owner = {}
        who = f"process {owner.get('pid', '?')}"
        if owner.get("command"):
            who += f" ({owner['command']}, since {owner.get('time', '?')})"
        raise OutputError(f"{self.what} {self.given} is in use by {who}; wait for it to finish or "
                          "choose another --out")

    def _clear_leftovers(self) -> None:
        """Remove staging folders (and temporary files) of runs into this folder whose
        process is gone: each carries an .owner.json that twinlift wrote."""
        prefix = f".{self.final.name}.partial-"
        for d in self.final.parent.glob(prefix + "*"):
            try:
                owner = json.loads((d / ".owner.json").read_text())
            except (OSError, ValueError):
                continue  # not one of ours: leave it
            if not isinstance(owner, dict) or not isinstance(owner.get("pid"), int):
                continue  # an .owner.json twinlift did not write
            if not _alive(owner):
                shutil.rmtree(d, ignore_errors=True)
        if self.final.is_dir():  # hidden partial files of an older twinlift's killed run
            for f in self.final.glob(".*.partial-*"):
                m = re.fullmatch(r"\.(?P<name>[^/]+)\.partial-(?P<pid>\d+)", f.name)
                if m is None or not _result_name(m["name"]):
                    continue  # not a name twinlift gives its files: leave it
                if not _alive({"pid": int(m["pid"])}) and f.is_file():
                    f.unlink(missing_ok=True)

    # ------------------------------------------------------------ writing
    def path(self, name: str) -> Path:
        """Where to write `name` (in the staging folder)."""
        if self.stage is None:
            raise RuntimeError("OutputFolder used outside its with-block")
        return self.stage / name

    def _old_record(self) -> dict:
        try:
            data = json.loads((self.final / RECORD).read_text())
            return data.get("files", {}) if isinstance(data, dict) else {}
        except (OSError, ValueError):
            return {}

    def commit(self, names: list[str], keep_others: bool = False) -> list[Path]:
        """Move the staged files `names` into the folder (summary.json last), replacing
        twinlift's own old files; record what was written. keep_others: add to the folder
        (e.g. view.html beside a run's results), keeping the other recorded files. Returns
        the final paths."""
        final = self.final
        new = [n for n in names if n != SUMMARY] + ([SUMMARY] if SUMMARY in names else [])
        for n in new:
            if not (self.stage / n).is_file():
                raise OutputError(f"{self.what} {self.given}: {n} was not written")
        try:
            final.mkdir(exist_ok=True)
            old = self._old_record()
            for n in new:  # nothing is moved unless every name is free or twinlift's own
                target = final / n
                if target.is_dir():
                    raise OutputError(f"{self.what} {self.given}: a folder named {n} is in the way; "
                                      "rename it or choose another --out")
                if target.exists() and (old.get(n) is None or file_sha256(target) != old[n]):
                    raise OutputError(f"{self.what} {self.given}: {n} exists and is not a file twinlift wrote "
                                      "(or it changed since); move it away or choose another --out")
            # the old summary goes first: from here until the new one is in, the folder
            # does not look complete
            if not keep_others:
                self._remove_if_ours(final / SUMMARY, old.get(SUMMARY))
                for n, digest in old.items():
                    if n not in new:
                        self._remove_if_ours(final / n, digest)
            record = {n: file_sha256(self.stage / n) for n in new}
            if keep_others:
                record = {**{n: d for n, d in old.items() if (final / n).is_file()}, **record}
            # the record before the summary: a folder whose summary is in has its record too
            # (a failure writing the record leaves no summary of this run)
            tmp = self.stage / RECORD
            tmp.write_text(json.dumps({"files": record, "written_by": _owner()}, indent=1))
            for n in new:
                if n == SUMMARY:
                    os.replace(tmp, final / RECORD)
                os.replace(self.stage / n, final / n)
                self.committed.append(n)
            if tmp.exists():
                os.replace(tmp, final / RECORD)
        except OutputError:
            raise
        except OSError as exc:
            raise OutputError(f"{self.what} {self.given}: cannot move the results in ({os_cause(exc)})") from None
        return [final / n for n in new]

    def _remove_if_ours(self, path: Path, digest: str | None) -> None:
        if digest is None or not path.is_file():
            return
        try:
            if file_sha256(path) == digest:
                path.unlink()
        except OSError:
            pass

    # ------------------------------------------------------------ the end
    def __exit__(self, exc_type, exc, tb) -> None:
        if self.stage is not None:
            shutil.rmtree(self.stage, ignore_errors=True)
            self.stage = None
        if self._lock_fd is not None:
            try:
                self._lock_path.unlink(missing_ok=True)
            except OSError:
                pass
            os.close(self._lock_fd)
            self._lock_fd = None
        if not self.committed:  # nothing of this run stayed: the folders it made go again
            for p in reversed(self._created_parents):
                try:
                    p.rmdir()
                except OSError:
                    break
            self._created_parents = []
