"""A small Language Server Protocol client for the tests: drives the real yaml-language-server
(npm, tests/editor/) over stdio as an editor does, to see its diagnostics, completions and
hovers on robobasis's files."""

from __future__ import annotations

import json
import queue
import shutil
import subprocess
import threading
from pathlib import Path
from typing import Any

EDITOR_TOOLS = Path(__file__).resolve().parent / "editor"
SERVER = EDITOR_TOOLS / "node_modules" / "yaml-language-server" / "bin" / "yaml-language-server"
SETTINGS = {
    "yaml": {
        "validate": True,
        "hover": True,
        "completion": True,
        "schemaStore": {"enable": False},
        "schemas": {},
    }
}
TIMEOUT = 60.0


def missing_tools() -> str | None:
    """Why the editor tools cannot run here, or None."""
    if shutil.which("node") is None:
        return "node is not installed (the README's test command needs it for the editor tests)"
    if not SERVER.is_file():
        return f"{SERVER} is missing: run `make test` (it runs npm ci in {EDITOR_TOOLS})"
    return None


class LanguageServer:
    """yaml-language-server in a child process; requests and notifications as JSON-RPC."""

    def __init__(self, root: Path) -> None:
        self._process = subprocess.Popen(
            ["node", str(SERVER), "--stdio"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
        )
        self._next_id = 0
        self._responses: dict[int, queue.Queue[Any]] = {}
        self._diagnostics: dict[str, queue.Queue[list[dict[str, Any]]]] = {}
        self._lock = threading.Lock()
        threading.Thread(target=self._read, daemon=True).start()
        self.request(
            "initialize",
            {
                "processId": None,
                "rootUri": root.as_uri(),
                "capabilities": {
                    "workspace": {"configuration": True},
                    "textDocument": {
                        "completion": {"completionItem": {"snippetSupport": False}},
                        "hover": {"contentFormat": ["plaintext", "markdown"]},
                        "publishDiagnostics": {},
                    },
                },
            },
        )
        self.notify("initialized", {})
        self.notify("workspace/didChangeConfiguration", {"settings": SETTINGS})

    def close(self) -> None:
        try:
            self.request("shutdown", None)
            self.notify("exit", None)
            self._process.wait(timeout=10)
        finally:
            if self._process.poll() is None:
                self._process.kill()

    def _send(self, message: dict[str, Any]) -> None:
        body = json.dumps({"jsonrpc": "2.0", **message}).encode()
        assert self._process.stdin is not None
        self._process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self._process.stdin.flush()

    def _read(self) -> None:
        stream = self._process.stdout
        assert stream is not None
        while True:
            length = 0
            while (line := stream.readline()) not in (b"\r\n", b""):
                if line.lower().startswith(b"content-length:"):
                    length = int(line.split(b":")[1])
            if not line:
                return
            message = json.loads(stream.read(length))
            if "id" in message and "method" in message:  # the server asks the client
                self._answer(message)
            elif "id" in message:
                self._box(self._responses, message["id"]).put(message)
            elif message.get("method") == "textDocument/publishDiagnostics":
                params = message["params"]
                self._box(self._diagnostics, params["uri"]).put(params["diagnostics"])

    def _box(self, boxes: dict[Any, queue.Queue[Any]], key: Any) -> queue.Queue[Any]:
        with self._lock:
            return boxes.setdefault(key, queue.Queue())

    def _answer(self, message: dict[str, Any]) -> None:
        result: Any = None
        if message["method"] == "workspace/configuration":  # "yaml", "editor", ...: ours or none
            result = [SETTINGS.get(item.get("section", "")) for item in message["params"]["items"]]
        self._send({"id": message["id"], "result": result})

    def request(self, method: str, params: Any) -> Any:
        with self._lock:
            self._next_id += 1
            number = self._next_id
        self._send({"id": number, "method": method, "params": params})
        reply = self._box(self._responses, number).get(timeout=TIMEOUT)
        if "error" in reply:
            raise RuntimeError(f"{method}: {reply['error']}")
        return reply["result"]

    def notify(self, method: str, params: Any) -> None:
        self._send({"method": method, "params": params})

    def open(self, path: Path, text: str | None = None) -> list[dict[str, Any]]:
        """Open the file as an editor does; the diagnostics the server publishes for it."""
        uri = path.resolve().as_uri()
        box = self._box(self._diagnostics, uri)
        while not box.empty():
            box.get_nowait()
        document = {
            "uri": uri,
            "languageId": "yaml",
            "version": 1,
            "text": text or path.read_text(),
        }
        self.notify("textDocument/didOpen", {"textDocument": document})
        diagnostics: list[dict[str, Any]] = box.get(timeout=TIMEOUT)
        return diagnostics

    def close_file(self, path: Path) -> None:
        self.notify("textDocument/didClose", {"textDocument": {"uri": path.resolve().as_uri()}})

    def completion(self, path: Path, line: int, character: int) -> list[str]:
        """Labels offered at a zero-based position."""
        result = self.request(
            "textDocument/completion",
            {
                "textDocument": {"uri": path.resolve().as_uri()},
                "position": {"line": line, "character": character},
            },
        )
        items = result.get("items", []) if isinstance(result, dict) else result or []
        return [item["label"] for item in items]

    def hover(self, path: Path, line: int, character: int) -> str:
        result = self.request(
            "textDocument/hover",
            {
                "textDocument": {"uri": path.resolve().as_uri()},
                "position": {"line": line, "character": character},
            },
        )
        if not result:
            return ""
        contents = result["contents"]
        return contents["value"] if isinstance(contents, dict) else str(contents)
