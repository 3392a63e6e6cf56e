"""External files: the registry, downloads from a local HTTP server (good, corrupt, cut short,
unreachable, silent), and the three ways a file gets verified (project sum, user sum, trust on first use)."""

import hashlib
import http.server
import logging
import shutil
import socket
import threading
import time
from pathlib import Path

import pytest

from ipl.data import fetch
from ipl.data.errors import DatasetError
from ipl.data.fetch import ExternalFile, describe_missing, ensure_file, load_registry, trusted_checksums, verify_file
from ipl.data.preference_transformer import RELEASE_URL, known_checksums

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data" / "preference_transformer"
REL = "d4rl/tiny.hdf5"
PAYLOAD = b"tiny external file\n" * 1000
DIGEST = hashlib.sha256(PAYLOAD).hexdigest()
UNREACHABLE = "http://127.0.0.1:9/x"  # discard port: connection refused


class _Handler(http.server.SimpleHTTPRequestHandler):
    hits: list

    def do_GET(self):
        self.hits.append(self.path)
        if self.path.startswith("/short/"):  # promise more than is sent, then hang up
            self.send_response(200)
            self.send_header("Content-Length", str(len(PAYLOAD) * 2))
            self.end_headers()
            self.wfile.write(PAYLOAD)
            self.close_connection = True
            return
        super().do_GET()

    def log_message(self, *args):
        pass


@pytest.fixture
def server(tmp_path):
    """Serves tmp_path/www at the returned base URL; ``server.hits`` lists the paths requested."""
    www = tmp_path / "www"
    www.mkdir()
    (www / "tiny.hdf5").write_bytes(PAYLOAD)
    hits = []
    handler = type("Handler", (_Handler,), {"hits": hits})
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), lambda *a: handler(*a, directory=str(www)))
    thread = threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True)
    thread.start()
    base = f"http://127.0.0.1:{httpd.server_address[1]}"
    yield type("Server", (), {"url": base, "hits": hits})
    httpd.shutdown()
    httpd.server_close()


def registry(url, sha256=DIGEST):
    return {REL: ExternalFile(path=REL, url=url, sha256=sha256, source="test server")}


def leftovers(folder):
    """Temporary download files (atomic_path names them .<name>.*) left behind."""
    return [p.name for p in folder.glob(".*")] if folder.exists() else []


def test_download_matches_the_projects_digest(tmp_path, server):
    res = tmp_path / "resources"
    path = ensure_file(REL, res, registry=registry(f"{server.url}/tiny.hdf5"))
    assert path == res / REL and path.read_bytes() == PAYLOAD
    assert leftovers(path.parent) == []
    assert not (res / fetch.LOCAL_SUMS).exists()  # a project-pinned file needs no local record


def test_mismatching_download_is_deleted(tmp_path, server):
    res = tmp_path / "resources"
    with pytest.raises(DatasetError, match="does not match.*deleted") as info:
        ensure_file(REL, res, registry=registry(f"{server.url}/tiny.hdf5", sha256="0" * 64))
    assert str((res / REL).absolute()) in str(info.value)
    assert not (res / REL).exists() and leftovers(res / "d4rl") == []


def test_unknown_digest_needs_a_user_sum_or_trust_on_first_use(tmp_path, server, caplog):
    res = tmp_path / "resources"
    reg = registry(f"{server.url}/tiny.hdf5", sha256=None)
    with pytest.raises(DatasetError) as info:
        ensure_file(REL, res, registry=reg)
    message = str(info.value)
    assert "no SHA-256" in message and fetch.LOCAL_SUMS in message and "allow-unpinned" in message
    assert server.hits == [] and not (res / REL).exists()  # refused before downloading

    with caplog.at_level(logging.WARNING, logger="ipl.data.fetch"):
        ensure_file(REL, res, registry=reg, allow_unpinned=True)
    assert (res / REL).read_bytes() == PAYLOAD
    assert trusted_checksums(res) == {REL: DIGEST}
    assert DIGEST in caplog.text and "pinned" in caplog.text

    assert verify_file(REL, res, registry=reg) == DIGEST  # now checked against the local pin
    ensure_file(REL, res, registry=reg)
    (res / REL).write_bytes(PAYLOAD + b"tampered")
    with pytest.raises(DatasetError, match=f"does not match your SHA-256 in .*{fetch.LOCAL_SUMS}.*left in place"):
        ensure_file(REL, res, registry=reg, allow_unpinned=True)
    assert (res / REL).exists()
    assert (res / fetch.LOCAL_SUMS).read_text().count(REL) == 1


def test_user_recorded_sum_is_used(tmp_path):
    res = tmp_path / "resources"
    (res / "d4rl").mkdir(parents=True)
    (res / REL).write_bytes(PAYLOAD)
    reg = registry(UNREACHABLE, sha256=None)
    with pytest.raises(DatasetError, match=f"has SHA-256 {DIGEST}.*add the line '{DIGEST}  {REL}'"):
        ensure_file(REL, res, registry=reg)
    (res / fetch.LOCAL_SUMS).write_text(f"# checked by hand\n{DIGEST}  ./{REL}")  # no trailing newline
    assert verify_file(REL, res, registry=reg) == DIGEST


def test_unreachable_server_fails_fast_with_the_fix(tmp_path):
    res = tmp_path / "resources"
    start = time.monotonic()
    with pytest.raises(DatasetError) as info:
        ensure_file(REL, res, registry=registry(UNREACHABLE), timeout=5)
    assert time.monotonic() - start < 5
    message = str(info.value)
    assert str(res / REL) in message and UNREACHABLE in message and str((res / REL).absolute()) in message
    assert "could not be downloaded" in message and not (res / REL).exists()


def test_silent_server_times_out(tmp_path):
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(1)  # accepts connections into the backlog, never answers
    try:
        start = time.monotonic()
        with pytest.raises(DatasetError, match="timeout"):
            ensure_file(REL, tmp_path, url=f"http://127.0.0.1:{listener.getsockname()[1]}/x",
                        registry=registry(UNREACHABLE), timeout=0.5)
        assert time.monotonic() - start < 3
    finally:
        listener.close()


def test_transfer_cut_short_leaves_nothing(tmp_path, server):
    res = tmp_path / "resources"
    with pytest.raises(DatasetError, match="could not be downloaded.*bytes"):
        ensure_file(REL, res, url=f"{server.url}/short/tiny.hdf5", registry=registry(UNREACHABLE))
    assert not (res / REL).exists() and leftovers(res / "d4rl") == []


def test_http_error_is_reported(tmp_path, server):
    with pytest.raises(DatasetError, match="HTTP 404"):
        ensure_file(REL, tmp_path, registry=registry(f"{server.url}/absent.hdf5"))


def test_user_placed_file_is_verified_without_network(tmp_path):
    res = tmp_path / "resources"
    (res / "d4rl").mkdir(parents=True)
    (res / REL).write_bytes(PAYLOAD)
    assert ensure_file(REL, res, registry=registry(UNREACHABLE)) == res / REL
    (res / REL).write_bytes(b"other")
    with pytest.raises(DatasetError, match="does not match the project's SHA-256.*left in place"):
        ensure_file(REL, res, registry=registry(UNREACHABLE))
    assert (res / REL).read_bytes() == b"other"


def test_paths_outside_the_resources_folder_are_refused(tmp_path):
    for bad in ("../escape.hdf5", "/etc/passwd", ""):
        with pytest.raises(DatasetError, match="not a path relative"):
            ensure_file(bad, tmp_path, registry=registry(UNREACHABLE))


def test_unknown_file_without_url(tmp_path):
    with pytest.raises(DatasetError, match="not a file the project knows"):
        ensure_file("d4rl/unknown.hdf5", tmp_path, registry={})


def test_local_sums_file_format(tmp_path):
    (tmp_path / fetch.LOCAL_SUMS).write_text(f"{DIGEST} *a.npz\n\n{'A' * 64}  b/c.hdf5\n")
    assert trusted_checksums(tmp_path) == {"a.npz": DIGEST, "b/c.hdf5": "a" * 64}
    (tmp_path / fetch.LOCAL_SUMS).write_text("not a digest  a.npz\n")
    with pytest.raises(DatasetError, match="line 1"):
        trusted_checksums(tmp_path)
    (tmp_path / fetch.LOCAL_SUMS).write_text(f"{DIGEST}  a.npz\n{'0' * 64}  a.npz\n")
    with pytest.raises(DatasetError, match="twice"):
        trusted_checksums(tmp_path)


def test_registry_entries_and_checksums():
    reg = load_registry()
    assert len(reg) == 54  # 48 for the benchmark track, 6 MetaWorld files of the IPL release
    pt = {k.removeprefix("preference_transformer/"): v for k, v in reg.items() if k.startswith("preference_transformer/")}
    assert len(pt) == 40
    assert {k: v.sha256 for k, v in pt.items() if v.sha256} == known_checksums()
    assert len(known_checksums()) == 30
    for name, entry in pt.items():
        assert entry.url == f"{RELEASE_URL}/{name}"
    d4rl = {k: v for k, v in reg.items() if k.startswith("d4rl/")}
    assert sorted(d4rl) == sorted(f"d4rl/{e}-{q}-v2.hdf5" for e in ("hopper", "walker2d")
                                  for q in ("medium-replay", "medium-expert"))
    for key, entry in d4rl.items():  # the server spells the dataset with underscores
        stem = Path(key).stem.rsplit("-", 1)[0]
        env, quality = stem.split("-", 1)
        assert entry.url.endswith(f"/gym_mujoco_v2/{env}_{quality.replace('-', '_')}-v2.hdf5")
    robomimic = [k for k in reg if k.startswith("robomimic/")]
    assert sorted(robomimic) == sorted(f"robomimic/{t}/{k}/low_dim.hdf5" for t in ("lift", "can") for k in ("ph", "mh"))
    for key in robomimic:
        assert reg[key].url == f"http://downloads.cs.stanford.edu/downloads/rt_benchmark/{key.removeprefix('robomimic/')}"


def test_registry_refuses_a_disagreeing_checksum_file(tmp_path, monkeypatch):
    import ipl.data.preference_transformer as pt

    assert fetch.PT_CHECKSUMS == pt.CHECKSUMS
    lines = pt.CHECKSUMS.read_text().splitlines()
    name = lines[0].split()[1].removeprefix("./")
    wrong = tmp_path / "pt.sha256"
    wrong.write_text("\n".join(["f" * 64 + "  ./" + name] + lines[1:]) + "\n")
    monkeypatch.setattr(fetch, "PT_CHECKSUMS", wrong)
    with pytest.raises(DatasetError, match=name):
        load_registry()
    wrong.write_text("\n".join(lines[1:]) + "\n")  # a digest the checksum file lacks
    with pytest.raises(DatasetError, match=name):
        load_registry()


def test_describe_missing_lists_url_and_target(tmp_path):
    res = tmp_path / "resources"
    (res / "d4rl").mkdir(parents=True)
    (res / REL).write_bytes(PAYLOAD)
    text = describe_missing([REL, "d4rl/hopper-medium-replay-v2.hdf5"], res)
    assert REL not in text.replace("hopper-medium-replay-v2", "")
    assert "http://rail.eecs.berkeley.edu/datasets/offline_rl/gym_mujoco_v2/hopper_medium_replay-v2.hdf5" in text
    assert str((res / "d4rl/hopper-medium-replay-v2.hdf5").absolute()) in text
    assert describe_missing([REL], res) == ""


def test_cli_exit_codes(tmp_path, server, capsys):
    res = tmp_path / "resources"
    assert fetch.main([REL, "--resources", str(res), "--url", f"{server.url}/tiny.hdf5", "--allow-unpinned"]) == 0
    assert (res / REL).exists()
    assert fetch.main(["d4rl/hopper-medium-replay-v2.hdf5", "--resources", str(res), "--url", UNREACHABLE,
                       "--allow-unpinned", "--timeout", "2"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "Traceback" not in err
    assert fetch.main([REL, "x.npz", "--resources", str(res), "--url", UNREACHABLE]) == 1


@pytest.mark.skipif(not SHARED.exists(), reason=f"real label files not present at {SHARED}")
def test_real_label_file_verifies_without_network(tmp_path):
    rel = "preference_transformer/hopper-medium-expert-v2/num100_human_train.npz"
    target = tmp_path / "resources" / rel
    target.parent.mkdir(parents=True)
    shutil.copy(SHARED / rel.removeprefix("preference_transformer/"), target)
    assert ensure_file(rel, tmp_path / "resources", url=UNREACHABLE) == target
    assert verify_file(rel, tmp_path / "resources") == known_checksums()[rel.removeprefix("preference_transformer/")]
    assert fetch._read_sums(SHARED / "SHA256SUMS") == known_checksums()  # the shared copy's list is the project's
