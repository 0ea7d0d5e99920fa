"""The replay file: one offline page with MeshCat's viewer, each mesh stored once, packed
losslessly; written atomically, refused with the reason when it cannot be."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.replay.errors import ReplayError
from robobasis.core.replay.html import pack, replay_html, unpack, write_replay
from robobasis.core.replay.meshes import visual_parts
from robobasis.core.replay.recording import Recording

from ._replays import payload, record_run


@pytest.fixture(scope="module")
def baxter_run(registry: RobotRegistry) -> Recording:
    return record_run(registry, "baxter")[0]


def test_pack_round_trips_and_stores_each_array_once() -> None:
    """Arrays come back bit for bit, in place of their markers; an array used twice is
    stored once; the rest of the document is unchanged."""
    a = np.arange(12, dtype=np.float32).reshape(4, 3)
    b = np.array([0, 1, 2, 2, 3, 0], dtype=np.uint32)
    document = {"x": [a, {"y": b, "again": a.copy()}], "n": 3, "s": "text"}
    back, arrays = unpack(pack(document))
    assert len(arrays) == 2 and back["n"] == 3 and back["s"] == "text"
    assert np.array_equal(arrays[back["x"][0]["$blob"]], a.reshape(-1))
    assert np.array_equal(arrays[back["x"][1]["y"]["$blob"]], b)
    assert back["x"][1]["again"] == back["x"][0]


def test_the_page_carries_the_viewer_and_every_mesh_once(baxter_run: Recording) -> None:
    """The page embeds MeshCat's viewer and its script tags stay closed; Baxter's two arms
    share their meshes' arrays (fewer arrays than mesh parts need)."""
    page = replay_html(baxter_run)
    assert "MeshCat.Viewer" in page and page.count("<script") == page.count("</script>")
    document, arrays = unpack(payload(page))
    meshes = [p for p in visual_parts(baxter_run.robots["baxter"].robot.model) if p.mesh]
    distinct = {id(p.mesh) for p in meshes}
    mesh_arrays = sum(
        1
        for c in document["commands"]
        if c["type"] == "set_object" and "/robots/" in c["path"]
        for g in c["object"]["geometries"]
        if g["type"] == "BufferGeometry"
    )
    assert mesh_arrays == len(meshes) > len(distinct)
    stored = {a.tobytes() for a in arrays}
    assert len(stored) == len(arrays)  # no array twice
    kinds = [c["type"] for c in document["commands"]]
    assert kinds.count("set_animation") == 1 and document["robots"] == ["baxter"]
    assert [s["label"] for s in document["steps"]] == [s.label for s in baxter_run.steps]


def test_a_replay_into_a_missing_folder_is_refused(baxter_run: Recording, tmp_path: Path) -> None:
    """write_replay names the folder that does not exist and writes nothing."""
    target = tmp_path / "nowhere" / "replay.html"
    with pytest.raises(ReplayError, match=f"{target}: its folder {target.parent} does not exist"):
        write_replay(baxter_run, target)
    assert not target.parent.exists()
