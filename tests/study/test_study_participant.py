"""The scripted participant of dialogue sessions answers from what it sees and wants."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from hiviscont.study.participant import ScriptedParticipant
from hiviscont.study.scoring import PlacedObject
from hiviscont.study.session import load_sessions
from hiviscont.workcell import DEFAULT_WORKCELL

REPAIRS = Path(__file__).resolve().parents[2] / "sim_assets" / "study_repairs"


def _pick(name: str, object_type: str, dx: float, dy: float) -> PlacedObject:
    x, y = DEFAULT_WORKCELL.pick_area.centre_xy
    return PlacedObject(name, object_type, x + dx, y + dy, 0.0, 0.015)


def test_answers_name_what_sets_the_wanted_object_apart_and_corrections_follow_the_truth():
    session = load_sessions([REPAIRS / "rep-01.yaml"])[0]  # wants green square blocks for the floor
    participant = ScriptedParticipant(session, replace(session.participant, max_turns=5))
    table = [_pick("t1", "green_square_tile", 0.0, 0.05), _pick("b1", "green_square_block", 0.0, -0.05),
             _pick("r1", "red_short_rectangular_block", 0.08, 0.0)]
    question = {"id": 1, "attempt": 1, "kind": "which", "node_index": 1}
    assert participant.answer(question, table) == "I'd like the green square blocks"  # colour is shared
    again = participant.answer({**question, "attempt": 2}, table)
    assert again.startswith("the green square block ")  # with where it lies
    assert participant.answer({"id": 2, "attempt": 1, "kind": "change", "node_index": 1}, table) == "yes"
    assert participant.answer({"id": 3, "attempt": 1, "kind": "change", "node_index": 3}, table) == "no"
    assert participant.questions == 3
    # a tile placed for node 1 while a block is still in the pick area: rejected
    participant.watch(table)
    task_x, task_y = DEFAULT_WORKCELL.task_area.centre_xy
    placed = [PlacedObject("t1", "green_square_tile", task_x, task_y, 0.0, 0.005), *table[1:]]
    assert participant.after_placement(1, placed) == "no, that's the wrong piece"
    assert participant.after_placement(1, placed) is None  # said once; the tile is no longer new
    assert len(participant.turns) == 5  # max_turns reached: it says nothing more
    assert participant.answer({"id": 5, "attempt": 1, "kind": "which", "node_index": 2}, placed) is None
