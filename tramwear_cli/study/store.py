"""The result store of one scenario run (docs/design.md §6): a folder of atomically written files.

Layout::

    <store>/
      scenario.yaml            the resolved scenario (defaults filled, overrides applied)
      manifest.json            hash, versions, command, overrides, times, unit counts, jobs
      cases.parquet            one row per case: case_id, label, swept parameters, case_json
      settled/<case_id>.npz    settled curving state + no-OOR baseline of a case
      units/<case_id>/<excited_wheel>-<order:03d>.parquet   one file per work unit
      etc.parquet              the ETC table (written by ``tramwear etc``)
      figures/                 ETC figures
      .lock                    held (flock) while a run writes

Every file is written to a temporary name in the same folder and renamed into place, so an
interrupted run leaves only complete files; temporary leftovers are removed by the next run.
Units are keyed by case id, so a changed scenario gets new ids and never reuses stale units.
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import shutil
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, NamedTuple

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from tramwear_cli.wheels import WHEELS

TMP_MARK = ".tmp"


class StoreError(Exception):
    """A user error about the result store (locked, foreign, not a store)."""


class UnitKey(NamedTuple):
    """One work unit: a case, the wheel that carries the OOR, and one order."""

    case_id: str
    excited_wheel: str
    order: int


def unit_status_of(statuses: list[str]) -> str:
    """Status of a unit from its rows' statuses: failed > nonlinear > ok (no rows: failed)."""
    if not statuses or any(s not in ("ok", "nonlinear") for s in statuses):
        return "failed"
    return "nonlinear" if "nonlinear" in statuses else "ok"


def utc_now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file and ``os.replace`` (atomic on POSIX)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}{TMP_MARK}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_table(path: Path, table: pa.Table) -> None:
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    atomic_write_bytes(path, sink.getvalue().to_pybytes())


class ResultStore:
    """A result store folder; creating the object touches nothing on disk."""

    def __init__(self, root: Path | str):
        self.root = Path(root)

    # -- paths -------------------------------------------------------------------------------
    @property
    def scenario_path(self) -> Path:
        return self.root / "scenario.yaml"

    @property
    def manifest_path(self) -> Path:
        return self.root / "manifest.json"

    @property
    def cases_path(self) -> Path:
        return self.root / "cases.parquet"

    @property
    def etc_path(self) -> Path:
        return self.root / "etc.parquet"

    @property
    def figures_dir(self) -> Path:
        return self.root / "figures"

    @property
    def units_dir(self) -> Path:
        return self.root / "units"

    @property
    def settled_dir(self) -> Path:
        return self.root / "settled"

    def unit_path(self, key: UnitKey) -> Path:
        return self.units_dir / key.case_id / f"{key.excited_wheel}-{key.order:03d}.parquet"

    def settled_path(self, case_id: str) -> Path:
        return self.settled_dir / f"{case_id}.npz"

    def is_store(self) -> bool:
        return self.manifest_path.is_file() or self.scenario_path.is_file()

    # -- lock ----------------------------------------------------------------------------------
    @contextmanager
    def lock(self) -> Iterator[None]:
        """Hold the store's lock (``flock`` on ``.lock``; the kernel releases it if the process
        dies). Raises ``StoreError`` when another run holds it."""
        self.check_writable()
        path = self.root / ".lock"
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise
                holder = os.pread(fd, 512, 0).decode(errors="replace").strip() or "another process"
                raise StoreError(
                    f"{self.root}: the result store is in use by {holder}; wait for that run to "
                    "finish (or stop it), or write to another folder with --out"
                ) from None
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"tramwear run pid {os.getpid()} on {socket.gethostname()} since {utc_now()}\n".encode(), 0)
            try:
                yield
            finally:
                os.ftruncate(fd, 0)
                fcntl.flock(fd, fcntl.LOCK_UN)
        finally:
            os.close(fd)

    def check_writable(self) -> None:
        """Create the store folder if needed; ``StoreError`` (one line) if that is impossible:
        the path or a parent is a file, permission is denied, the file system is read-only."""
        if self.root.exists() and not self.root.is_dir():
            raise StoreError(f"{self.root}: is a file, not a folder; --out must name a result store folder")
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            probe = self.root / f".write-test.{os.getpid()}{TMP_MARK}"
            probe.touch()
            probe.unlink()
        except OSError as exc:
            what = exc.strerror or type(exc).__name__
            where = f" ({exc.filename})" if exc.filename and str(exc.filename) != str(self.root) else ""
            raise StoreError(f"{self.root}: cannot write a result store there: {what}{where}; "
                             "choose another folder with --out") from None

    def lock_holder(self) -> str | None:
        """Who holds the store's lock (the text ``lock`` wrote), or None when no run holds it."""
        path = self.root / ".lock"
        if not path.is_file():
            return None
        try:
            fd = os.open(path, os.O_RDONLY)
        except OSError:
            return None
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
            except OSError:
                return os.pread(fd, 512, 0).decode(errors="replace").strip() or "another process"
            fcntl.flock(fd, fcntl.LOCK_UN)
            return None
        finally:
            os.close(fd)

    # -- housekeeping ------------------------------------------------------------------------------
    def remove_temporaries(self) -> int:
        """Delete temporary files left by an interrupted run; returns how many."""
        count = 0
        if self.root.is_dir():
            for tmp in self.root.rglob(f".*{TMP_MARK}*"):
                if tmp.is_file():
                    tmp.unlink(missing_ok=True)
                    count += 1
        return count

    def clear(self) -> None:
        """Remove the results of earlier runs (``--fresh``); refuses folders that are not stores."""
        if not self.root.exists():
            return
        entries = [p for p in self.root.iterdir() if p.name != ".lock"]
        if entries and not self.is_store():
            raise StoreError(
                f"{self.root}: is not a tramwear result store (no manifest.json or scenario.yaml); "
                "refusing to delete it for --fresh; choose another --out"
            )
        for name in ("units", "settled", "figures"):
            shutil.rmtree(self.root / name, ignore_errors=True)
        for name in ("scenario.yaml", "manifest.json", "cases.parquet", "etc.parquet"):
            (self.root / name).unlink(missing_ok=True)

    # -- metadata ----------------------------------------------------------------------------------
    def write_json(self, path: Path, data: dict[str, Any]) -> None:
        atomic_write_bytes(path, (json.dumps(data, indent=2, sort_keys=False) + "\n").encode())

    def read_manifest(self) -> dict[str, Any] | None:
        if not self.manifest_path.is_file():
            return None
        return json.loads(self.manifest_path.read_text())

    def write_text(self, path: Path, text: str) -> None:
        atomic_write_bytes(path, text.encode())

    def write_cases(self, frame: pd.DataFrame) -> None:
        atomic_write_table(self.cases_path, pa.Table.from_pandas(frame, preserve_index=False))

    def read_cases(self) -> pd.DataFrame:
        return pd.read_parquet(self.cases_path)

    # -- units -------------------------------------------------------------------------------------
    def has_unit(self, key: UnitKey) -> bool:
        return self.unit_path(key).is_file()

    def write_unit(self, key: UnitKey, table: pa.Table) -> None:
        atomic_write_table(self.unit_path(key), table)

    def unit_status(self, key: UnitKey) -> str | None:
        """``"failed"`` if a row of the unit file failed, else ``"nonlinear"`` if one is
        nonlinear, else ``"ok"``; None if absent."""
        path = self.unit_path(key)
        if not path.is_file():
            return None
        return unit_status_of(pq.read_table(path, columns=["status"]).column("status").to_pylist())

    def unit_keys(self) -> list[UnitKey]:
        """Every unit file in the store (whatever run wrote it): cases in the order of
        ``cases.parquet`` (others after them), then excited wheel, then order."""
        if not self.units_dir.is_dir():
            return []
        keys = []
        for folder in self.units_dir.iterdir():
            if not folder.is_dir():
                continue
            for path in folder.glob("*.parquet"):
                wheel, _, order = path.stem.rpartition("-")
                if path.name.startswith(".") or not wheel or not order.isdigit():
                    continue  # temporaries and foreign files
                keys.append(UnitKey(folder.name, wheel, int(order)))
        rank = {}
        if self.cases_path.is_file():
            rank = {cid: i for i, cid in enumerate(pq.read_table(self.cases_path, columns=["case_id"])
                                                   .column("case_id").to_pylist())}
        wheel_rank = {w: i for i, w in enumerate(WHEELS)}
        return sorted(keys, key=lambda k: (rank.get(k.case_id, len(rank)), k.case_id,
                                           wheel_rank.get(k.excited_wheel, len(wheel_rank)), k.excited_wheel, k.order))

    def read_units(self, keys: list[UnitKey] | None = None) -> pd.DataFrame:
        """All rows of the given units that exist, in the order of ``keys`` (default: every
        unit in the store, ``unit_keys()``)."""
        keys = self.unit_keys() if keys is None else keys
        tables = [pq.read_table(self.unit_path(k)) for k in keys if self.has_unit(k)]
        if not tables:
            return pd.DataFrame()
        return pa.concat_tables(tables, promote_options="default").to_pandas()
