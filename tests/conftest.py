import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")

ROOT = Path(__file__).parents[1]
DATA = Path(__file__).parent / "data"
GOLDEN = DATA / "golden"


@pytest.fixture
def runner():
    return CliRunner()


@pytest.fixture(autouse=True)
def _isolated_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("NESYC_CACHE_DIR", str(tmp_path / "cache"))


@pytest.fixture
def llm_server(monkeypatch):
    """A local OpenAI-compatible server on 127.0.0.1 (tests/llm_server.py), stopped after the test."""
    from llm_server import LLMServer

    monkeypatch.setenv("NESYC_LLM_BACKOFF", "0")
    monkeypatch.setenv("OPENAI_API_KEY", "dummy")
    # teardown stops it; the lifetime only ends a server a killed run left behind. 120 s was shorter than
    # the tabletop baselines test under load, which then failed with 'connection refused'
    server = LLMServer(lifetime=1800.0, hang_limit=10.0).start()
    yield server
    server.stop()
