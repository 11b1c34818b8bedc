"""A campaign's folder: locked, appended to as samples finish, resumable after a kill.

    DIR/.campaign.lock     an advisory lock (fcntl.flock) held while a campaign writes here;
                           the kernel releases it when the process ends, even by SIGKILL
    DIR/.journal.jsonl     line 1: the header (the campaign's fingerprint and size); then
                           one JSON line per finished sample, appended, flushed and fsynced
                           as it finishes (a killed campaign loses at most the samples
                           that were flying)
    DIR/runs.parquet, campaign.json, summary.txt, fig_*.png, samples/<id>.parquet
                           written from the journal, each atomically (a temporary file
                           beside it, then os.replace)

A non-empty folder is refused unless resume (continue the campaign the journal describes,
refused if the campaign or its samples differ) or overwrite (start again: the campaign's
own files are removed, nothing else).
"""

from __future__ import annotations

import errno
import json
import os
import re
import time
from pathlib import Path

from ..errors import ConfigError, OutputError
from ..io.results import finite, os_cause

JOURNAL = ".journal.jsonl"
LOCK = ".campaign.lock"
FORMAT = 1
RUNS = "runs.parquet"           # one row per sample
META = "campaign.json"          # provenance, the sample table, statistics
SUMMARY = "summary.txt"         # the printed table
SERIES_DIR = "samples"          # samples/<id>.parquet (save_series)
FIGURE_PREFIX = "fig_"          # fig_*.png
#: the files a campaign writes (beside its figures and SERIES_DIR)
OWN_FILES = (RUNS, META, SUMMARY, JOURNAL)


def _owner() -> dict:
    import sys
    cmd = " ".join(os.path.basename(a) if i == 0 else a for i, a in enumerate(sys.argv))
    return {"pid": os.getpid(), "command": cmd[:200], "time": time.strftime("%Y-%m-%d %H:%M:%S")}


def write_atomic(path: Path, data: bytes) -> Path:
    """Write data to path through a temporary file beside it and os.replace (OutputError)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"{path}: writing failed ({os_cause(exc)})") from None
    return path


class CampaignFolder:
    """One campaign's access to its output folder (see the module docstring)."""

    def __init__(self, folder, resume: bool = False, overwrite: bool = False, given_as: str = "--out"):
        self.given = str(folder)
        self.path = Path(os.path.normpath(os.path.abspath(os.fspath(folder))))
        self.resume = resume
        self.overwrite = overwrite
        self.what = given_as
        self._fd = None
        self._journal_fd = None
        self.header: dict | None = None
        self.done: dict[int, dict] = {}
        self.duplicates = 0

    # ------------------------------------------------------------ lock and checks
    def __enter__(self) -> "CampaignFolder":
        if self.resume and self.overwrite:
            raise ConfigError(f"{self.what} {self.given}: --resume and --overwrite exclude each other "
                              "(resume continues the campaign, overwrite starts it again)")
        p = self.path
        if p.exists() and not p.is_dir():
            raise ConfigError(f"{self.what} {self.given}: exists and is not a folder")
        import fcntl  # POSIX (Linux, macOS): twinlift runs there only (README)
        for _ in range(3):
            try:
                p.mkdir(parents=True, exist_ok=True)
                created = not (p / LOCK).exists()
                fd = os.open(p / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as exc:
                raise OutputError(f"{self.what} {self.given}: cannot use it ({os_cause(exc)})") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                os.close(fd)
                if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    self._refuse()
                raise OutputError(f"{self.what} {self.given}: cannot lock it ({os_cause(exc)})") from None
            try:   # the lock file we hold is still the one at its name (not one a refused run removed)
                if os.fstat(fd).st_ino == os.stat(p / LOCK).st_ino:
                    break
            except OSError:
                pass
            os.close(fd)
        else:
            raise OutputError(f"{self.what} {self.given}: cannot lock it (its lock file keeps changing)")
        os.ftruncate(fd, 0)
        os.write(fd, json.dumps(_owner()).encode())
        self._fd = fd
        try:
            self._check_contents()
        except BaseException:
            if created:   # a refused folder keeps nothing of this attempt (removed while still held)
                (p / LOCK).unlink(missing_ok=True)
            self.__exit__(None, None, None)
            raise
        return self

    def _refuse(self) -> None:
        try:
            owner = json.loads((self.path / LOCK).read_text() or "{}")
        except (OSError, ValueError):
            owner = {}
        who = f"process {owner.get('pid', '?')}"
        if owner.get("command"):
            who += f" ({owner['command']}, since {owner.get('time', '?')})"
        raise OutputError(f"{self.what} {self.given} is in use by {who}; wait for it to finish or choose another --out")

    def _check_contents(self) -> None:
        journal = self.path / JOURNAL
        if journal.is_file():   # a campaign's folder: temporary files of a killed one (the lock
            # says none is running), by the names write_atomic gives them, nothing else
            for leftover in list(self.path.glob(".*.tmp-*")) + list(self.path.glob(f"{SERIES_DIR}/.*.tmp-*")):
                m = re.fullmatch(r"\.(?P<name>.+)\.tmp-\d+", leftover.name)
                if m is None or not leftover.is_file():
                    continue
                n = m["name"]
                if leftover.parent == self.path / SERIES_DIR:
                    ours = re.fullmatch(r"\d+\.parquet", n) is not None
                else:
                    ours = n in OWN_FILES or (n.startswith(FIGURE_PREFIX) and n.endswith(".png"))
                if ours:
                    leftover.unlink(missing_ok=True)
        others = sorted(x.name for x in self.path.iterdir() if x.name != LOCK)
        if not others:
            return
        if self.resume:
            if not journal.is_file():
                raise ConfigError(f"{self.what} {self.given}: --resume: no campaign to resume here (no {JOURNAL}); "
                                  "choose an empty folder to start one")
            return
        if self.overwrite:
            self.remove_own_files()
            return
        if journal.is_file():
            raise ConfigError(f"{self.what} {self.given} holds a campaign; use --resume to continue it, --overwrite "
                              "to start it again, or another --out")
        raise ConfigError(f"{self.what} {self.given} exists, is not empty and holds no twinlift campaign; "
                          "choose another --out")

    def remove_own_files(self) -> None:
        """Remove what the campaign in this folder wrote, nothing else.

        Only a folder holding a campaign journal is a campaign's: elsewhere --overwrite is
        refused. Removed: OWN_FILES, the figures campaign.json lists as written, and
        samples/<id>.parquet (the journal's series); a file the user put here stays."""
        if not (self.path / JOURNAL).is_file():
            raise ConfigError(f"{self.what} {self.given} exists, is not empty and holds no twinlift campaign "
                              f"(no {JOURNAL}); --overwrite replaces only a campaign's own files: choose "
                              "another --out")
        listed: list = []
        try:
            listed = json.loads((self.path / META).read_text()).get("files", [])
        except (OSError, ValueError, AttributeError):
            pass
        try:
            for n in OWN_FILES:
                if n != JOURNAL:
                    (self.path / n).unlink(missing_ok=True)
            for n in listed:
                if isinstance(n, str) and n.startswith(FIGURE_PREFIX) and n.endswith(".png") and "/" not in n:
                    (self.path / n).unlink(missing_ok=True)
            s = self.path / SERIES_DIR
            if s.is_dir():
                for f in s.glob("*.parquet"):
                    if f.stem.isdigit():
                        f.unlink()
                try:
                    s.rmdir()
                except OSError:
                    pass
            (self.path / JOURNAL).unlink(missing_ok=True)   # last: a failure above leaves it a campaign's folder
        except OSError as exc:
            raise OutputError(f"{self.what} {self.given}: cannot remove the old campaign's files "
                              f"({os_cause(exc)})") from None

    # ------------------------------------------------------------ the journal
    def open_journal(self, header: dict) -> dict[int, dict]:
        """Start the journal, or (resume) check it and return what it holds.

        Parameters
        ----------
        header : dict
            fingerprint ({campaign, mission, samples, software} hashes), samples, ...

        Returns
        -------
        dict
            {sample: row} of the samples done ({} for a new campaign).

        Raises
        ------
        twinlift.ConfigError
            resume, and the journal is another campaign's (one line naming what differs).
        """
        journal = self.path / JOURNAL
        if self.resume and journal.is_file():
            self._read(journal)
            old = (self.header or {}).get("fingerprint", {})
            new = header["fingerprint"]
            for part, words in (("campaign", "the campaign file differs"), ("mission", "the base mission file differs"),
                                ("samples", "the samples differ"), ("software", "twinlift's version differs")):
                if old.get(part) != new.get(part):
                    raise ConfigError(f"{self.what} {self.given}: --resume: {words} from that of the campaign in "
                                      f"this folder ({JOURNAL}); resume that campaign, or use --overwrite to start "
                                      "this one again")
        else:
            self.done = {}
        try:
            self._journal_fd = os.open(journal, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
            if not self.resume or self.header is None:
                os.ftruncate(self._journal_fd, 0)
                self._append({"type": "header", "format": FORMAT, **header})
                self.header = header
        except OSError as exc:
            raise OutputError(f"{journal}: cannot write it ({os_cause(exc)})") from None
        return dict(self.done)

    def _read(self, journal: Path) -> None:
        """Read the journal; a last line cut by a kill is dropped (and cut off the file)."""
        try:
            raw = journal.read_bytes()
        except OSError as exc:
            raise OutputError(f"{journal}: cannot read it ({os_cause(exc)})") from None
        good = raw.rfind(b"\n") + 1
        if good < len(raw):
            try:
                with open(journal, "r+b") as fh:
                    fh.truncate(good)
            except OSError as exc:
                raise OutputError(f"{journal}: cannot repair it ({os_cause(exc)})") from None
        lines = raw[:good].decode("utf-8", errors="replace").splitlines()
        self.header, self.done, self.duplicates = None, {}, 0
        for k, line in enumerate(lines):
            try:
                rec = json.loads(line)
            except ValueError:
                raise ConfigError(f"{journal}: line {k + 1} is not a journal record; the folder does not hold "
                                  "a campaign twinlift can resume (use --overwrite)") from None
            if k == 0:
                if rec.get("type") != "header" or rec.get("format") != FORMAT:
                    raise ConfigError(f"{journal}: not a twinlift campaign journal (format {FORMAT}); use --overwrite")
                self.header = rec
            elif rec.get("type") == "sample":
                i = int(rec["row"]["sample"])
                if i in self.done:
                    self.duplicates += 1
                else:
                    self.done[i] = rec["row"]

    def _append(self, record: dict) -> None:
        line = (json.dumps(finite(record), allow_nan=False, separators=(",", ":")) + "\n").encode()
        os.write(self._journal_fd, line)   # one write of a whole line (O_APPEND)
        os.fsync(self._journal_fd)

    def record(self, row: dict) -> None:
        """Append one finished sample's row to the journal (flushed and fsynced)."""
        try:
            self._append({"type": "sample", "row": row})
        except OSError as exc:
            raise OutputError(f"{self.path / JOURNAL}: writing failed ({os_cause(exc)})") from None
        self.done[int(row["sample"])] = row

    def write(self, name: str, data: bytes) -> Path:
        """Write a file of the campaign (a name inside the folder) atomically."""
        target = self.path / name
        if target.parent != self.path:
            target.parent.mkdir(parents=True, exist_ok=True)
        return write_atomic(target, data)

    # ------------------------------------------------------------ the end
    def __exit__(self, *exc) -> None:
        if self._journal_fd is not None:
            os.close(self._journal_fd)
            self._journal_fd = None
        if self._fd is not None:
            os.close(self._fd)   # releases the lock (the lock file stays: no race on its name)
            self._fd = None
