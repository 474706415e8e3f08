"""Atomic writes give files the user's umask, like a plain open() (mkstemp alone would make them 0600)."""

import os
import stat

import pytest

from socialmdp.atomic import atomic_write, current_umask, write_json_atomic


@pytest.fixture(params=[0o022, 0o077, 0o002])
def umask(request):
    old = os.umask(request.param)
    yield request.param
    os.umask(old)


def mode(path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_json_and_other_files_follow_the_umask(tmp_path, umask):
    assert current_umask() == umask
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    written = write_json_atomic(tmp_path / "trajectory.json", {"a": 1})
    other = atomic_write(tmp_path / "still.bin", lambda p: p.write_bytes(b"\0"))
    assert mode(written) == mode(other) == mode(plain) == 0o666 & ~umask


def test_a_failed_write_leaves_nothing(tmp_path):
    def fail(path):
        path.write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(tmp_path / "x.json", fail)
    assert list(tmp_path.iterdir()) == []


def test_a_symlink_is_followed_and_kept(tmp_path):
    target = tmp_path / "real.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    write_json_atomic(link, {"a": 1})
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().strip().startswith("{")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.json", "real.json"]


def test_an_existing_file_keeps_its_mode_and_its_hard_links(tmp_path):
    private = tmp_path / "private.json"
    private.write_text("old")
    private.chmod(0o600)
    write_json_atomic(private, {"a": 1})
    assert mode(private) == 0o600
    other = tmp_path / "other_name.json"
    os.link(private, other)
    write_json_atomic(private, {"b": 2})
    assert other.read_text() == private.read_text() and '"b"' in other.read_text()
    assert os.stat(other).st_ino == os.stat(private).st_ino
    assert sorted(p.name for p in tmp_path.iterdir()) == ["other_name.json", "private.json"]


@pytest.mark.parametrize("kind", ["fifo", "device", "symlink_to_fifo"])
def test_a_fifo_or_device_node_is_refused_and_kept(tmp_path, kind):
    node = tmp_path / "node"
    if kind == "device":
        if os.geteuid() != 0:
            pytest.skip("making a device node needs root")
        os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # what /dev/null is
    else:
        os.mkfifo(node)
    path = node
    if kind == "symlink_to_fifo":
        path = tmp_path / "link"
        path.symlink_to(node)
    before = os.stat(node).st_mode
    with pytest.raises(ValueError, match="not a regular file"):
        write_json_atomic(path, {"a": 1})
    assert os.stat(node).st_mode == before
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted({"node", path.name})
