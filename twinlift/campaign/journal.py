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

    DIR/.campaign-files.json
                           the record of the files the campaign wrote (name: sha256),
                           rewritten with each of them; each series file's sha256 is in
                           its sample's journal line

A non-empty folder is refused unless resume (continue the campaign the journal describes,
refused if the campaign or its samples differ) or overwrite (start again). An overwrite is
a transaction, as a twinlift-sim results folder is (io/outdir.py): the new campaign is
written into a staging folder beside DIR (.DIR.campaign-partial-<pid>) and swapped in only
when it is complete; then the old campaign's files are removed, and only those its record
(or its journal, for the series) lists with an unchanged sha256. A new campaign that fails
or is interrupted leaves DIR as it was (issue 27).
"""

from __future__ import annotations

import errno
import json
import os
import re
import shutil
import time
from pathlib import Path

from ..errors import ConfigError, OutputError
from ..io.outdir import _alive, file_sha256
from ..io.results import finite, os_cause

JOURNAL = ".journal.jsonl"
LOCK = ".campaign.lock"
FORMAT = 1
RUNS = "runs.parquet"           # one row per sample
META = "campaign.json"          # provenance, the sample table, statistics
SUMMARY = "summary.txt"         # the printed table
SERIES_DIR = "samples"          # samples/<id>.parquet (save_series)
FIGURE_PREFIX = "fig_"          # fig_*.png
FILES_RECORD = ".campaign-files.json"   # {"files": {name: sha256}} of what the campaign wrote
#: the files a campaign writes (beside its figures and SERIES_DIR)
OWN_FILES = (RUNS, META, SUMMARY, JOURNAL, FILES_RECORD)
STAGE_INFIX = ".campaign-partial-"      # the staging folder of an --overwrite: .DIR.campaign-partial-<pid>


def _owner() -> dict:
    import sys
    cmd = " ".join(os.path.basename(a) if i == 0 else a for i, a in enumerate(sys.argv))
    from ..io.outdir import _start_time
    return {"pid": os.getpid(), "started": _start_time(os.getpid()), "command": cmd[:200],
            "time": time.strftime("%Y-%m-%d %H:%M:%S")}


def is_journal(path: Path) -> bool:
    """Whether path is a campaign journal twinlift wrote (its first line is the header)."""
    try:
        with open(path, "rb") as fh:
            first = json.loads(fh.readline(1 << 20) or b"{}")
    except (OSError, ValueError):
        return False
    return isinstance(first, dict) and first.get("type") == "header" and first.get("format") == FORMAT


def own_files(folder: Path) -> dict[str, str | None]:
    """The files of the campaign in folder that it wrote and nobody changed since:
    {relative name: sha256, or None for the journal (append-only, known by its header)}.
    A file is listed only if the record (FILES_RECORD), or for samples/<id>.parquet its
    sample's journal line, gives its current sha256."""
    folder = Path(folder)
    out: dict[str, str | None] = {}
    if not is_journal(folder / JOURNAL):
        return out
    out[JOURNAL] = None
    recorded: dict = {}
    try:
        data = json.loads((folder / FILES_RECORD).read_text())
        recorded = data.get("files", {}) if isinstance(data, dict) else {}
    except (OSError, ValueError):
        pass
    try:
        for line in (folder / JOURNAL).read_text(errors="replace").splitlines()[1:]:
            try:
                rec = json.loads(line)
            except ValueError:
                continue
            if isinstance(rec, dict) and isinstance(rec.get("series"), dict):
                recorded.setdefault(rec["series"].get("name"), rec["series"].get("sha256"))
    except OSError:
        pass
    for name, digest in recorded.items():
        if not isinstance(name, str) or not isinstance(digest, str) or name.startswith("/") or ".." in name:
            continue
        f = folder / name
        try:
            if f.is_file() and not f.is_symlink() and file_sha256(f) == digest:
                out[name] = digest
        except OSError:
            pass
    if (folder / FILES_RECORD).is_file():
        out[FILES_RECORD] = None
    return out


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
        self.final = Path(os.path.normpath(os.path.abspath(os.fspath(folder))))
        self.path = self.final          # where the files are written: final, or the staging folder
        self.staged = False             # an --overwrite: the new campaign is written aside
        self.files: dict[str, str] = {}  # what this campaign wrote (FILES_RECORD)
        self.series: dict[int, str] = {}  # sample: sha256 of its series file
        self._legacy = False            # resuming a campaign written before FILES_RECORD existed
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
        try:   # what the lock file said before: put back on exit (a refused or failed run changes no byte)
            self._lock_was = os.pread(fd, 1 << 16, 0)
        except OSError:
            self._lock_was = b""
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
            self._stage()
            return
        if journal.is_file():
            raise ConfigError(f"{self.what} {self.given} holds a campaign; use --resume to continue it, --overwrite "
                              "to start it again, or another --out")
        raise ConfigError(f"{self.what} {self.given} exists, is not empty and holds no twinlift campaign; "
                          "choose another --out")

    def _stage(self) -> None:
        """--overwrite in a campaign's folder: the new campaign goes into a staging folder
        beside it (nothing in the folder is touched until commit)."""
        if not is_journal(self.final / JOURNAL):
            raise ConfigError(f"{self.what} {self.given} exists, is not empty and holds no twinlift campaign "
                              f"(no {JOURNAL}); --overwrite replaces only a campaign's own files: choose "
                              "another --out")
        ours = own_files(self.final)
        for n in (RUNS, META, SUMMARY):   # names the new campaign will write: refused now, not at the end
            if (self.final / n).exists() and n not in ours:
                raise OutputError(f"{self.what} {self.given}: {n} exists and is not a file this campaign wrote "
                                  "(or it changed since); move it away or choose another --out")
        parent = self.final.parent
        for d in parent.glob(f".{self.final.name}{STAGE_INFIX}*"):   # of killed overwrites (their owner gone)
            try:
                owner = json.loads((d / ".owner.json").read_text())
            except (OSError, ValueError):
                continue
            if isinstance(owner, dict) and isinstance(owner.get("pid"), int) and not _alive(owner):
                shutil.rmtree(d, ignore_errors=True)
        stage = parent / f".{self.final.name}{STAGE_INFIX}{os.getpid()}"
        try:
            if stage.exists():
                shutil.rmtree(stage)
            stage.mkdir()
            (stage / ".owner.json").write_text(json.dumps(_owner()))
        except OSError as exc:
            raise OutputError(f"{self.what} {self.given}: cannot make its staging folder {stage.name} "
                              f"({os_cause(exc)})") from None
        self.path, self.staged = stage, True

    def commit(self) -> None:
        """Swap a staged (--overwrite) campaign in: check that every new file's name is free
        or the old campaign's own, remove the old campaign.json first (from then on the
        folder does not look complete), then the old campaign's other files (own_files()),
        move the new files in, campaign.json last. Nothing else in the folder is touched."""
        if not self.staged:
            return
        stage, final = self.path, self.final
        new = sorted(str(f.relative_to(stage)) for f in stage.rglob("*") if f.is_file() and f.name != ".owner.json")
        old = own_files(final)
        for n in new:
            target = final / n
            if target.is_dir() or ((target.exists() or target.is_symlink()) and n not in old):
                raise OutputError(f"{self.what} {self.given}: {n} exists and is not a file the old campaign wrote "
                                  "(or it changed since); the old campaign is kept; move it away and run again")
        order = [n for n in new if n not in (META, FILES_RECORD)] + [n for n in (FILES_RECORD, META) if n in new]
        try:
            if META in old:
                (final / META).unlink(missing_ok=True)
            for n in old:
                if n not in new and n != META:
                    (final / n).unlink(missing_ok=True)
            for n in order:
                (final / n).parent.mkdir(exist_ok=True)
                os.replace(stage / n, final / n)
            s = final / SERIES_DIR
            if s.is_dir() and not any(s.iterdir()):
                s.rmdir()
        except OSError as exc:
            raise OutputError(f"{self.what} {self.given}: cannot move the new campaign in ({os_cause(exc)})") from None
        shutil.rmtree(stage, ignore_errors=True)
        self.path, self.staged = final, False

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
            self._legacy = not (self.path / FILES_RECORD).is_file()
            self.files = {n: d for n, d in own_files(self.path).items()
                          if d is not None and n != FILES_RECORD and not n.startswith(SERIES_DIR + "/")}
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
                try:
                    i = int(rec["row"]["sample"])
                    if not isinstance(rec["row"], dict):
                        raise TypeError
                except (KeyError, TypeError, ValueError):
                    raise ConfigError(f"{journal}: line {k + 1}: a sample record without a valid row.sample; the "
                                      "folder does not hold a campaign twinlift can resume (use --overwrite)") from None
                if i in self.done:
                    self.duplicates += 1
                else:
                    self.done[i] = rec["row"]
                    if isinstance(rec.get("series"), dict) and isinstance(rec["series"].get("sha256"), str):
                        self.series[i] = rec["series"]["sha256"]

    def _append(self, record: dict) -> None:
        line = (json.dumps(finite(record), allow_nan=False, separators=(",", ":")) + "\n").encode()
        os.write(self._journal_fd, line)   # one write of a whole line (O_APPEND)
        os.fsync(self._journal_fd)

    def record(self, row: dict, series_sha256: str | None = None) -> None:
        """Append one finished sample's row to the journal (flushed and fsynced), with the
        sha256 of its series file if one was written (write_series)."""
        rec = {"type": "sample", "row": row}
        if series_sha256 is not None:
            rec["series"] = {"name": f"{SERIES_DIR}/{int(row['sample'])}.parquet", "sha256": series_sha256}
        try:
            self._append(rec)
        except OSError as exc:
            raise OutputError(f"{self.path / JOURNAL}: writing failed ({os_cause(exc)})") from None
        self.done[int(row["sample"])] = row

    def write(self, name: str, data: bytes) -> Path:
        """Write a file of the campaign (a name inside the folder) atomically, and record it
        (FILES_RECORD: name and sha256). A file of that name that this campaign did not
        write (a user's) is never replaced: OutputError."""
        target = self.path / name
        self._check_free(name, target)
        if target.parent != self.path:
            target.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(target, data)
        import hashlib
        self.files[name] = hashlib.sha256(data).hexdigest()
        write_atomic(self.path / FILES_RECORD, json.dumps({"files": self.files}, indent=1).encode())
        return target

    def write_series(self, sample: int, data: bytes) -> str:
        """Write samples/<id>.parquet atomically; its sha256 (for record(), the journal line)."""
        import hashlib
        name = f"{SERIES_DIR}/{int(sample)}.parquet"
        target = self.path / name
        self._check_free(name, target, int(sample))
        target.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(target, data)
        digest = hashlib.sha256(data).hexdigest()
        self.series[int(sample)] = digest
        return digest

    def _check_free(self, name: str, target: Path, sample: int | None = None) -> None:
        if not (target.exists() or target.is_symlink()):
            return
        if target.is_file() and not target.is_symlink():
            digest = self.series.get(sample) if sample is not None else self.files.get(name)
            if digest is None and self._legacy and sample is None and (
                    name in (RUNS, META, SUMMARY) or name.startswith(FIGURE_PREFIX)):
                return   # resume of a campaign an older twinlift wrote (no FILES_RECORD): its own names
            try:
                if digest is not None and file_sha256(target) == digest:
                    return
            except OSError:
                pass
        raise OutputError(f"{self.what} {self.given}: {name} exists and is not a file this campaign wrote "
                          "(or it changed since); move it away or choose another --out")

    # ------------------------------------------------------------ the end
    def __exit__(self, *exc) -> None:
        if self.staged:   # not committed: the new campaign is dropped, the folder stays as it was
            shutil.rmtree(self.path, ignore_errors=True)
            self.path, self.staged = self.final, False
        if self._journal_fd is not None:
            os.close(self._journal_fd)
            self._journal_fd = None
        if self._fd is not None:
            try:
                os.ftruncate(self._fd, 0)
                os.pwrite(self._fd, getattr(self, "_lock_was", b""), 0)
            except OSError:
                pass
            os.close(self._fd)   # releases the lock (the lock file stays: no race on its name)
            self._fd = None
