"""Result store: atomic writes, temporary leftovers, lock, --fresh safety (issue 2, docs/design.md §6)."""

import multiprocessing
import os
import time

import pyarrow as pa
import pytest

from tramwear_cli.study.store import ResultStore, StoreError, UnitKey, atomic_write_bytes


def test_atomic_write_leaves_no_temporary(tmp_path):
    target = tmp_path / "a" / "b.bin"
    atomic_write_bytes(target, b"123")
    assert target.read_bytes() == b"123"
    assert [p.name for p in target.parent.iterdir()] == ["b.bin"]


def test_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "x.bin"
    atomic_write_bytes(target, b"old")

    def broken_replace(src, dst):
        raise OSError("disk gone")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError):
        atomic_write_bytes(target, b"new")
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["x.bin"]  # the temporary is removed


def test_remove_temporaries(tmp_path):
    store = ResultStore(tmp_path)
    (tmp_path / "units" / "c").mkdir(parents=True)
    (tmp_path / "units" / "c" / ".front_outer-001.parquet.123.tmp").write_bytes(b"partial")
    (tmp_path / "settled").mkdir()
    (tmp_path / "settled" / ".c.npz.9.tmp.npz").write_bytes(b"partial")
    (tmp_path / "units" / "c" / "front_outer-002.parquet").write_bytes(b"complete")
    assert store.remove_temporaries() == 2
    assert store.has_unit(UnitKey("c", "front_outer", 2))


def test_unit_status(tmp_path):
    store = ResultStore(tmp_path)
    ok, bad = UnitKey("c", "front_outer", 1), UnitKey("c", "front_outer", 2)
    store.write_unit(ok, pa.table({"status": ["ok", "ok"]}))
    store.write_unit(bad, pa.table({"status": ["ok", "failed"]}))
    assert store.unit_status(ok) == "ok"
    assert store.unit_status(bad) == "failed"
    assert store.unit_status(UnitKey("c", "front_outer", 3)) is None


def test_lock_refuses_a_second_holder(tmp_path):
    store = ResultStore(tmp_path)
    with store.lock():
        with pytest.raises(StoreError, match=r"in use by tramwear run pid \d+.*--out"):
            with ResultStore(tmp_path).lock():
                pass
    with store.lock():  # released
        pass


def _hold_lock(path, ready_file):
    with ResultStore(path).lock():
        open(ready_file, "w").close()
        time.sleep(60)  # killed by the test long before


def test_lock_across_processes_and_released_when_holder_dies(tmp_path):
    ready = tmp_path / "ready"
    holder = multiprocessing.get_context("spawn").Process(target=_hold_lock, args=(tmp_path / "store", ready))
    holder.start()
    try:
        deadline = time.time() + 30
        while not ready.exists() and time.time() < deadline:
            time.sleep(0.05)
        assert ready.exists()
        with pytest.raises(StoreError, match="in use by"):
            with ResultStore(tmp_path / "store").lock():
                pass
        holder.kill()  # a killed run must not leave the store locked
        holder.join(10)
        with ResultStore(tmp_path / "store").lock():
            pass
    finally:
        if holder.is_alive():
            holder.kill()
        holder.join(10)


def test_clear_refuses_a_folder_that_is_not_a_store(tmp_path):
    (tmp_path / "thesis.tex").write_text("precious")
    with pytest.raises(StoreError, match="is not a tramwear result store"):
        ResultStore(tmp_path).clear()
    assert (tmp_path / "thesis.tex").exists()
