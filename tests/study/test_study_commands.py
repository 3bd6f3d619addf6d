"""The `hiviscont study` and `hiviscont train` command lines (no graph)."""

from __future__ import annotations

from pathlib import Path

import yaml

from hiviscont.cli import main
from hiviscont.paths import sim_assets_dir


def test_check_only_accepts_the_public_sessions(capsys):
    assert main(["study", "--check-only"]) == 0
    out = capsys.readouterr().out
    assert "8 sessions, 8 valid, 0 invalid" in out and "pub-04: 5 nodes, 7 inventory objects" in out


def test_check_only_reports_an_invalid_session(tmp_path: Path, capsys):
    raw = yaml.safe_load((sim_assets_dir() / "study" / "pub-01.yaml").read_text())
    raw["demonstration"][0]["object"] = "purple_square_tile"
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(raw))
    assert main(["study", "--check-only", "--sessions", str(tmp_path / "bad.yaml"),
                 str(sim_assets_dir() / "study" / "pub-02.yaml")]) == 1
    out = capsys.readouterr().out
    assert "2 sessions, 1 valid, 1 invalid" in out and "unknown house leaf 'purple_square_tile'" in out


def test_study_without_a_trained_memory_says_what_to_run(tmp_path: Path, capsys):
    code = main(["study", "--models", "falcon", "--out", str(tmp_path), "--memory",
                 f"falcon={tmp_path / 'none'}"])
    assert code == 2
    assert "hiviscont train --domain house --split study" in capsys.readouterr().err


def test_train_handles_only_the_study_split(capsys):
    assert main(["train", "--split", "vqa"]) == 2
    assert "only --split study" in capsys.readouterr().err
