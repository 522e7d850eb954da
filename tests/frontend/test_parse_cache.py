"""translator/frontend/parse_cache.py: the parsed model kept between processes is the parser's own,
positions included; anything else (another text, a broken file, a directory others can
write) is parsed anew."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from translator.frontend import parse_cache
from translator.errors import HatpError
from translator.frontend.parser import parse_hatp

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "clean_table_6_2.hatp"


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.delenv("HATP_ASP_PARSE_CACHE", raising=False)
    return tmp_path / f"hatp-asp-{os.getuid()}"


def counting_parse():
    calls = []

    def parse(text, path):
        calls.append(path)
        return parse_hatp(text, path)
    return parse, calls


def positions(domain):
    return ([a.pos for a in domain.actions] + [m.pos for m in domain.methods] +
            [iv.pos for iv in domain.initial] + [e.pos for e in domain.belief_management])


def test_a_kept_model_is_the_parsers_own_positions_included(cache_dir):
    text = SCENARIO.read_text()
    parse, calls = counting_parse()
    first = parse_cache.parsed(text, str(SCENARIO), parse)
    again = parse_cache.parsed(text, str(SCENARIO), parse)
    assert calls == [str(SCENARIO)]            # parsed once, then loaded
    assert again == first == parse_hatp(text, str(SCENARIO))
    assert positions(again) == positions(first) and positions(again)[0].line > 1
    assert [type(e).__name__ for e in again.belief_management] == ["BmEntry"] * 3
    # the singletons stay singletons (the model compares them with `is`)
    from translator.model import UNKNOWN
    assert any(iv.value is UNKNOWN for iv in again.initial)


def test_another_text_or_file_name_is_parsed_anew(cache_dir):
    text = SCENARIO.read_text()
    parse, calls = counting_parse()
    parse_cache.parsed(text, "a.hatp", parse)
    other = parse_cache.parsed(text.replace("cost { 1 }", "cost { 3 }", 1), "a.hatp", parse)
    moved = parse_cache.parsed(text, "b.hatp", parse)
    assert calls == ["a.hatp", "a.hatp", "b.hatp"]
    assert moved.actions[0].pos.file == "b.hatp"
    assert other != moved


def test_a_broken_file_is_parsed_anew_and_replaced(cache_dir):
    text = SCENARIO.read_text()
    parse, calls = counting_parse()
    parse_cache.parsed(text, "a.hatp", parse)
    (kept,) = cache_dir.glob("model-*.pickle")
    kept.write_bytes(b"\x80\x05not a pickle")
    assert parse_cache.parsed(text, "a.hatp", parse) == parse_hatp(text, "a.hatp")
    assert parse_cache.parsed(text, "a.hatp", parse) is not None
    assert len(calls) == 2                     # the broken one was parsed and written again


def test_a_directory_others_can_write_is_never_read(cache_dir):
    cache_dir.mkdir(mode=0o700)
    os.chmod(cache_dir, 0o777)
    parse, calls = counting_parse()
    text = SCENARIO.read_text()
    parse_cache.parsed(text, "a.hatp", parse)
    parse_cache.parsed(text, "a.hatp", parse)
    assert len(calls) == 2 and not list(cache_dir.iterdir())


def test_the_cache_can_be_turned_off(cache_dir, monkeypatch):
    monkeypatch.setenv("HATP_ASP_PARSE_CACHE", "0")
    parse, calls = counting_parse()
    text = SCENARIO.read_text()
    parse_cache.parsed(text, "a.hatp", parse)
    parse_cache.parsed(text, "a.hatp", parse)
    assert len(calls) == 2 and not cache_dir.exists()


def test_an_error_is_reported_every_time(cache_dir):
    parse, calls = counting_parse()
    for _ in range(2):
        with pytest.raises(HatpError, match="bad.hatp:1:1"):
            parse_cache.parsed("nonsense {", "bad.hatp", parse)
    assert len(calls) == 2


def test_a_kept_model_loads_without_lark(tmp_path):
    # a fresh process that finds the model imports neither the parser nor lark
    env = dict(os.environ, TMPDIR=str(tmp_path))
    env.pop("HATP_ASP_PARSE_CACHE", None)
    code = ("import sys\n"
            "from translator.frontend.load import load_scenario\n"
            f"load_scenario([{str(SCENARIO)!r}])\n"
            "print('lark' in sys.modules, 'translator.frontend.parser' in sys.modules)\n")
    runs = [subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True,
                           text=True, check=True).stdout.split() for _ in range(2)]
    assert runs == [["True", "True"], ["False", "False"]]


def test_the_least_recently_used_models_are_removed_beyond_the_bound(cache_dir, monkeypatch):
    from translator.cache import files as cache_files
    monkeypatch.setattr(cache_files, "KEEP", 3)
    text = SCENARIO.read_text()
    parse, calls = counting_parse()
    for t, name in enumerate(["a.hatp", "b.hatp", "c.hatp"], 1):
        before = set(cache_dir.glob("model-*.pickle")) if cache_dir.exists() else set()
        parse_cache.parsed(text, name, parse)
        (new,) = set(cache_dir.glob("model-*.pickle")) - before
        os.utime(new, (t * 100, t * 100))         # used in this order (file times are coarse)
    calls.clear()
    parse_cache.parsed(text, "a.hatp", parse)     # a hit: a is now the most recently used
    assert calls == []
    parse_cache.parsed(text, "d.hatp", parse)     # a miss: written, and the oldest removed
    assert calls == ["d.hatp"]
    assert len(list(cache_dir.glob("model-*.pickle"))) == 3
    calls.clear()
    for name in ("a.hatp", "c.hatp", "d.hatp"):
        parse_cache.parsed(text, name, parse)
    assert calls == []                            # still kept
    parse_cache.parsed(text, "b.hatp", parse)
    assert calls == ["b.hatp"]                    # b, the least recently used, was removed


def test_a_dead_writers_temporary_file_is_removed_when_old(cache_dir):
    from translator.cache import files as cache_files
    text = SCENARIO.read_text()
    parse, _ = counting_parse()
    parse_cache.parsed(text, "a.hatp", parse)
    old, fresh = cache_dir / ".model-x.pickle.1.ab.tmp", cache_dir / ".model-y.pickle.2.cd.tmp"
    old.write_bytes(b"half")
    fresh.write_bytes(b"half")
    os.utime(old, (1000, 1000))
    parse_cache.parsed(text, "b.hatp", parse)     # a write: the directory is trimmed
    assert not old.exists() and fresh.exists()
    assert len(list(cache_dir.glob("model-*.pickle"))) == 2 and cache_files.STALE > 60


def test_kept_files_are_the_users_alone(cache_dir):
    parse, _ = counting_parse()
    parse_cache.parsed(SCENARIO.read_text(), "a.hatp", parse)
    assert oct(os.lstat(cache_dir).st_mode & 0o777) == oct(0o700)
    (kept,) = cache_dir.glob("model-*.pickle")
    assert oct(os.lstat(kept).st_mode & 0o777) == oct(0o600)
