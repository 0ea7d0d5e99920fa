"""The replay file: one self-contained HTML page that opens offline, with no server.

The page carries MeshCat's viewer (its three.js bundle, from the meshcat package), the
scene's commands and the animation, and a panel of the run's steps. The commands travel as
one gzip-compressed payload (the browser's DecompressionStream unpacks it): a JSON header
and the binary arrays of the meshes, each array stored once however many parts use it (both
of Baxter's arms draw the same meshes). `replay.html#t=12.5` opens paused at 12.5 s; a step
in the panel seeks to its start. More hash parameters, for tests and links: `hide=ur5,baxter`
(or `hide=robots`) hides robots, `panel=0` hides the steps' panel.
"""

from __future__ import annotations

import base64
import gzip
import hashlib
import html
import json
import struct
from pathlib import Path
from typing import Any

import numpy as np
from robobasis.core.fileio.atomic import write_atomically
from robobasis.core.replay.animation import animation_command
from robobasis.core.replay.errors import ReplayError
from robobasis.core.replay.recording import Recording
from robobasis.core.replay.scene import TYPED_ARRAYS, scene_commands


def replay_html(recording: Recording, title: str | None = None) -> str:
    """The replay page of a recording."""
    commands = scene_commands(recording)
    commands.append(animation_command(recording))
    steps = [
        {
            "label": s.label,
            "robot": s.robot,
            "behavior": s.behavior,
            "status": s.status,
            "reason": s.reason,
            "message": s.message,
            "start": round(s.start, 3),
            "end": round(s.end, 3),
        }
        for s in recording.steps
    ]
    payload = pack(
        {
            "commands": commands,
            "steps": steps,
            "robots": list(recording.robots),
            "duration": recording.duration,
        }
    )
    name = title or f"robobasis replay: {Path(recording.file).name or 'run'}"
    return (
        _PAGE.replace("%TITLE%", html.escape(name))
        .replace("%VIEWER%", _viewer_js())
        .replace("%PAYLOAD%", base64.b64encode(payload).decode("ascii"))
    )


def write_replay(recording: Recording, path: Path, title: str | None = None) -> Path:
    """Write the replay page to path (atomically); ReplayError if it cannot be written."""
    if not path.parent.is_dir():
        raise ReplayError(f"{path}: its folder {path.parent} does not exist")
    try:
        write_atomically(path, replay_html(recording, title))
    except OSError as exc:
        raise ReplayError(f"{path}: cannot write the replay ({exc.strerror})") from None
    return path


def pack(document: dict[str, Any]) -> bytes:
    """gzip(JSON length, JSON, arrays): numpy arrays become {"$blob": k}, each distinct one
    stored once, 4-byte aligned, described in the header's "blobs" (offsets from the end of
    the header)."""
    blobs: list[bytes] = []
    described: list[dict[str, Any]] = []
    index: dict[bytes, int] = {}
    offset = 0

    def lift(value: Any) -> Any:
        nonlocal offset
        if isinstance(value, np.ndarray):
            data = np.ascontiguousarray(value).tobytes()
            digest = hashlib.sha1(data + str(value.dtype).encode()).digest()
            if digest not in index:
                index[digest] = len(blobs)
                blobs.append(data + b"\0" * (-len(data) % 4))
                kind = TYPED_ARRAYS[str(value.dtype)][0]
                described.append({"type": kind, "offset": offset, "length": int(value.size)})
                offset += len(blobs[-1])
            return {"$blob": index[digest]}
        if isinstance(value, dict):
            return {k: lift(v) for k, v in value.items()}
        if isinstance(value, list | tuple):
            return [lift(v) for v in value]
        return value

    body = lift(document)
    head = json.dumps({**body, "blobs": described}, separators=(",", ":")).encode()
    head += b" " * (-len(head) % 4)  # the arrays start 4-byte aligned, after the header
    return gzip.compress(struct.pack("<I", len(head)) + head + b"".join(blobs), mtime=0)


def unpack(payload: bytes) -> tuple[dict[str, Any], list[np.ndarray]]:
    """The document and its arrays back from `pack` (what the page's script does)."""
    data = gzip.decompress(payload)
    (n,) = struct.unpack("<I", data[:4])
    document = json.loads(data[4 : 4 + n])
    kinds = {"Float32Array": np.float32, "Uint32Array": np.uint32}
    start = 4 + n
    arrays = [
        np.frombuffer(data, kinds[b["type"]], b["length"], start + b["offset"])
        for b in document["blobs"]
    ]
    return document, arrays


def _viewer_js() -> str:
    """MeshCat's viewer bundle, as the meshcat package ships it."""
    import importlib.util

    spec = importlib.util.find_spec("meshcat")
    if spec is None or spec.origin is None:
        raise ReplayError("the meshcat package is not installed (pip install meshcat)")
    bundle = Path(spec.origin).parent / "viewer" / "dist" / "main.min.js"
    if not bundle.is_file():
        raise ReplayError(f"meshcat's viewer bundle {bundle} is missing; reinstall meshcat")
    return bundle.read_text(encoding="utf-8").replace("</script", "<\\/script")


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>%TITLE%</title>
<style>
  body { margin: 0; font: 12px/1.35 system-ui, sans-serif; }
  #meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }
  #steps { position: absolute; left: 8px; bottom: 8px; width: 400px; max-height: 32vh;
           overflow-y: auto; background: rgba(255,255,255,0.9); border-radius: 4px;
           box-shadow: 0 1px 4px rgba(0,0,0,0.3); }
  #steps h1 { font-size: 13px; margin: 6px 8px; }
  #steps .legend { margin: 0 8px 4px; color: #444; }
  #steps table { border-collapse: collapse; width: 100%; }
  #steps td { padding: 1px 6px; cursor: pointer; vertical-align: top; }
  #steps tr.current { background: #ffe9a8; }
  #steps tr.refused td.status, #steps tr.failed td.status { color: #c00; font-weight: 600; }
  #steps td.message { color: #a00; font-size: 11px; }
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="steps"><h1>%TITLE%</h1>
<div class="legend">tool path: <b style="color:#1f78b4">commanded</b>,
<b style="color:#ff800d">executed</b>; target: <b style="color:#1a9933">reached</b>,
<b style="color:#d91a1a">not</b>; red links: a refused step's collision.
Controls: Open Controls, Animations.</div>
<table id="step-rows"></table></div>
<script>%VIEWER%</script>
<script id="replay-data" type="application/octet-stream">%PAYLOAD%</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
async function unpack() {
  const text = document.getElementById("replay-data").textContent.trim();
  const bytes = Uint8Array.from(atob(text), c => c.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
  const buffer = await new Response(stream).arrayBuffer();
  const n = new DataView(buffer).getUint32(0, true);
  const doc = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, n)));
  const kinds = {Float32Array: Float32Array, Uint32Array: Uint32Array};
  const arrays = doc.blobs.map(b => new kinds[b.type](buffer, 4 + n + b.offset, b.length));
  const fill = x => {
    if (Array.isArray(x)) return x.map(fill);
    if (x !== null && typeof x === "object") {
      if ("$blob" in x) return arrays[x["$blob"]];
      for (const k of Object.keys(x)) x[k] = fill(x[k]);
    }
    return x;
  };
  return {commands: doc.commands.map(fill), steps: doc.steps, robots: doc.robots};
}
function seek(t) {
  const a = viewer.animator;
  a.pause();
  a.seek(t);
  a.display_progress(t);
}
function show_steps(steps) {
  const rows = document.getElementById("step-rows");
  steps.forEach((s, k) => {
    const tr = document.createElement("tr");
    tr.className = s.status;
    tr.dataset.start = s.start;
    const cells = [s.start.toFixed(1) + " s", s.label, s.robot, s.status + " (" + s.reason + ")"];
    cells.forEach((c, i) => {
      const td = document.createElement("td");
      td.textContent = c;
      if (i === 3) td.className = "status";
      tr.appendChild(td);
    });
    tr.onclick = () => { location.hash = "t=" + s.start; };
    rows.appendChild(tr);
    if (s.status !== "succeeded" && s.message) {
      const more = document.createElement("tr");
      const td = document.createElement("td");
      td.colSpan = 4; td.className = "message"; td.textContent = s.message;
      more.appendChild(td); rows.appendChild(more);
    }
  });
  let shown = -1;
  const follow = () => {
    const t = viewer.animator.time;
    let k = -1;
    steps.forEach((s, i) => { if (s.start <= t + 0.001) k = i; });  // starts: 3 decimals
    if (k !== shown) {
      rows.querySelectorAll("tr.current").forEach(r => r.classList.remove("current"));
      const row = rows.querySelectorAll("tr[data-start]")[k];
      if (row) { row.classList.add("current"); row.scrollIntoView({block: "nearest"}); }
      shown = k;
    }
    requestAnimationFrame(follow);
  };
  follow();
}
function hash_params() {
  return new URLSearchParams(location.hash.replace(/^#/, ""));
}
function hash_time() {
  const t = parseFloat(hash_params().get("t"));
  return isFinite(t) ? t : 0;
}
function apply_hash() {
  const params = hash_params();
  const hidden = (params.get("hide") || "").split(",").filter(x => x);
  for (const name of replay_robots) {
    const visible = !(hidden.includes(name) || hidden.includes("robots"));
    viewer.handle_command({type: "set_property", path: "/robobasis/robots/" + name,
                           property: "visible", value: visible});
  }
  document.getElementById("steps").style.display = params.get("panel") === "0" ? "none" : "";
  seek(hash_time());
}
let replay_robots = [];
unpack().then(replay => {
  for (const command of replay.commands) viewer.handle_command(command);
  replay_robots = replay.robots;
  viewer.animator.play();
  show_steps(replay.steps);
  apply_hash();
  window.addEventListener("hashchange", apply_hash);
  requestAnimationFrame(() => requestAnimationFrame(() => {
    document.body.dataset.replay = "ready";
  }));
}).catch(error => {
  document.body.dataset.replay = "error: " + error;
  console.error(error);
});
</script>
</body>
</html>
"""


__all__ = ["pack", "replay_html", "unpack", "write_replay"]
