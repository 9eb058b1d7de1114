"""Saving never leaves a half-written file and keeps the previous version."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import pytest

from studio.core import atomic
from studio.core.atomic import atomic_write_bytes, backup_path


def test_new_file_then_replacement_keeps_a_backup(tmp_path: Path) -> None:
    target = tmp_path / "scene.eml"
    atomic_write_bytes(target, b"one")
    assert target.read_bytes() == b"one" and not backup_path(target).exists()
    atomic_write_bytes(target, b"two")
    assert target.read_bytes() == b"two"
    assert backup_path(target).read_bytes() == b"one"


def test_a_full_disk_mid_save_leaves_the_last_good_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "scene.eml"
    atomic_write_bytes(target, b"last good version")
    real_fsync = os.fsync

    def failing_fsync(fd: int) -> None:
        if backup_path(target).exists():  # the backup is written; the new content cannot be
            raise OSError(errno.ENOSPC, "No space left on device")
        real_fsync(fd)

    monkeypatch.setattr(atomic.os, "fsync", failing_fsync)
    with pytest.raises(OSError, match="No space left"):
        atomic_write_bytes(target, b"new version that never made it")
    assert target.read_bytes() == b"last good version"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.eml", "scene.eml~"]


def test_unwritable_folder_raises_and_leaves_nothing(tmp_path: Path) -> None:
    with pytest.raises(OSError):
        atomic_write_bytes(tmp_path / "no" / "such" / "folder.eml", b"x")
    assert list(tmp_path.iterdir()) == []


def test_permissions_of_the_file_are_kept(tmp_path: Path) -> None:
    target = tmp_path / "scene.eml"
    target.write_bytes(b"x")
    target.chmod(0o600)
    atomic_write_bytes(target, b"y")
    assert target.stat().st_mode & 0o777 == 0o600
