"""What protects the teaching station: who may reach it, and what a request may bring.

The server listens on 127.0.0.1 unless told otherwise. On any other address it requires a
token (printed at start, as Jupyter does) on every request: ``?token=`` (which sets the
cookie :data:`COOKIE`), the cookie, ``Authorization: Bearer``; a request without it is
refused with 403. On loopback, requests must name a loopback host (a page of another site
cannot reach it by DNS rebinding), and every POST must come from the page's own origin with
a JSON (or, for uploads, binary) body (:class:`Guard`).

A JSON body holds at most :data:`MAX_BODY` bytes, an upload at most :data:`MAX_UPLOAD`, and
an archive of answers at most :data:`MAX_MEMBERS` files of plain relative names that unpack
to at most :data:`MAX_UPLOAD` (:func:`unpack_archive`). Refused requests raise
:class:`TeachError`, which carries the HTTP status the page is answered with.
"""

from __future__ import annotations

import ipaddress
import json
import secrets
import tempfile
import zipfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from colourgym.utils._errors import ColourGymError

#: The largest JSON request body.
MAX_BODY = 2**20
#: The largest upload (model file or answers archive) and the most members of an archive.
MAX_UPLOAD = 64 * 2**20
MAX_MEMBERS = 20_000
#: The cookie that carries the token after a first ``?token=`` visit.
COOKIE = "colourgym_teach_token"


def is_loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address (``localhost`` included)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


class TeachError(ColourGymError):
    """A refused request: its HTTP status and, for names, suggestions."""

    def __init__(
        self, message: str, status: int = 400, suggestions: Iterable[str] | None = None
    ) -> None:
        super().__init__(message)
        self.status = status
        self.suggestions = list(suggestions or [])


class Guard:
    """ASGI middleware: the token off loopback, loopback hosts on loopback, same-origin POSTs.

    Parameters
    ----------
    app
        The ASGI app it guards.
    token
        The token every request must carry; ``None``: none is asked for.
    loopback
        Whether the server listens on a loopback address: requests must then name a
        loopback host.
    """

    def __init__(self, app: Any, *, token: str | None, loopback: bool) -> None:
        self.app = app
        self.token = token
        self.loopback = loopback

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        from starlette.requests import HTTPConnection

        conn = HTTPConnection(scope)
        why = self.refuse(conn, scope)
        if why is None:
            return await self.app(scope, receive, send)
        if scope["type"] == "websocket":
            # Refused before the handshake: the client sees 403.
            await receive()
            await send({"type": "websocket.close", "code": 1008})
            return
        from starlette.responses import PlainTextResponse

        await PlainTextResponse(why + "\n", status_code=403)(scope, receive, send)

    def refuse(self, conn: Any, scope: Any) -> str | None:
        """Why a request is refused, or ``None``."""
        host = (conn.headers.get("host") or "").rsplit(":", 1)[0]
        if self.loopback and not is_loopback(host):
            return f"refused: host {host!r} is not this loopback server"
        if self.token is not None:
            given = (
                conn.query_params.get("token")
                or conn.cookies.get(COOKIE)
                or conn.headers.get("authorization", "").removeprefix("Bearer ").strip()
            )
            if not given or not secrets.compare_digest(given, self.token):
                return "refused: this server needs its token (printed when it started): ?token=..."
        if scope["type"] == "http" and scope["method"] not in ("GET", "HEAD"):
            origin = conn.headers.get("origin")
            if origin is not None and origin.split("://", 1)[-1] != conn.headers.get("host"):
                return f"refused: a request from another site ({origin})"
            kind = conn.headers.get("content-type", "").split(";")[0].strip()
            if kind not in ("application/json", "application/octet-stream"):
                return "refused: POST a JSON body (application/json) or a file"
        return None


async def json_body(request: Any) -> dict[str, Any]:
    """A request's JSON object, of at most :data:`MAX_BODY` bytes (an empty body is ``{}``)."""
    raw = await request.body()
    if len(raw) > MAX_BODY:
        raise TeachError("the request is too large", 413)
    try:
        data = json.loads(raw or b"{}")
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise TeachError("the request body is not JSON") from None
    if not isinstance(data, dict):
        raise TeachError("the request body must be a JSON object")
    return data


async def receive_upload(request: Any) -> Path:
    """A request's body streamed to a temporary file, of at most :data:`MAX_UPLOAD` bytes.

    The caller removes the file; a refused or broken upload leaves none.
    """
    size = 0
    tmp = tempfile.NamedTemporaryFile(prefix="colourgym-upload-", delete=False)  # noqa: SIM115
    try:
        async for chunk in request.stream():
            size += len(chunk)
            if size > MAX_UPLOAD:
                raise TeachError(f"the upload is over {MAX_UPLOAD // 2**20} MiB", 413)
            tmp.write(chunk)
    except BaseException:
        tmp.close()
        Path(tmp.name).unlink(missing_ok=True)
        raise
    tmp.close()
    if size == 0:
        Path(tmp.name).unlink(missing_ok=True)
        raise TeachError("the upload is empty")
    return Path(tmp.name)


def unpack_archive(path: Path, root: Path) -> None:
    """Unpack the uploaded answers archive ``path`` into the folder ``root``, checked first.

    A ZIP of at most :data:`MAX_MEMBERS` members, plain relative names, the whole under
    :data:`MAX_UPLOAD` unpacked.
    """
    if not zipfile.is_zipfile(path):
        raise TeachError("the answers upload is not a ZIP archive (save one with Save answers)")
    try:
        with zipfile.ZipFile(path) as z:
            infos = z.infolist()
            if len(infos) > MAX_MEMBERS:
                raise TeachError(f"the archive holds over {MAX_MEMBERS} files")
            if sum(i.file_size for i in infos) > MAX_UPLOAD:
                raise TeachError(f"the archive unpacks to over {MAX_UPLOAD // 2**20} MiB")
            for info in infos:
                name = info.filename
                parts = Path(name).parts
                if (
                    name.startswith(("/", "\\"))
                    or ".." in parts
                    or ":" in name
                    or "\\" in name
                    or not parts
                ):
                    raise TeachError(f"the archive holds a file named {name!r}; only plain "
                                     "relative names are read")  # fmt: skip
                if not info.is_dir():
                    z.extract(info, root)
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
        raise TeachError(f"the answers archive is damaged ({exc})") from None


def check_inside(root: Path, rows: list[dict[str, str]]) -> None:
    """Check that every row's ``image`` and ``mask`` names a file inside ``root``.

    ``rows`` are those of the archive's ``labels.csv``, whose first row is its line 2.
    """
    inside = root.resolve()
    for lineno, row in enumerate(rows, 2):
        for key in ("image", "mask"):
            name = row.get(key) or ""
            target = (root / name).resolve()
            if not name or inside not in target.parents:
                raise TeachError(f"labels.csv line {lineno}: {key} {name!r} is not a file "
                                 "of the archive")  # fmt: skip
