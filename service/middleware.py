"""ASGI middleware: the request-body limit with gzip decoding, and request metrics.

:class:`BodyLimit` reads the body before the app does and refuses it with 413
as soon as it is over the limit: at once when ``Content-Length`` says so, else
when the bytes received pass it, and for a gzip or deflate body
(``Content-Encoding``) when the *decoded* size does (a small compressed body
cannot expand to gigabytes). The app then sees the decoded body, without
``Content-Encoding``.

A refused body is still read, and dropped, up to :data:`DRAIN_BYTES` past the
limit (not when the client sent ``Expect: 100-continue`` and is waiting), so
that a client that writes its whole body before reading gets the 413 rather
than a reset connection.

:class:`RequestMetrics` times every request and counts it by route and status.
"""

from __future__ import annotations

import time
import zlib
from collections.abc import Callable

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import ServiceError, detail_body
from service.metrics import Metrics, route_label

__all__ = ["DRAIN_BYTES", "BodyLimit", "RequestMetrics", "decode"]

_IDENTITY = ("", "identity")
DRAIN_BYTES = 64 * 1024 * 1024
"""How much of a refused body is read and dropped so that the client sees the 413."""
_ENCODINGS = {"gzip": 16 + zlib.MAX_WBITS, "x-gzip": 16 + zlib.MAX_WBITS, "deflate": zlib.MAX_WBITS}


def _too_large(limit: int, decoded: bool = False) -> ServiceError:
    what = "decoded request body" if decoded else "request body"
    return ServiceError.one(
        413,
        ["body"],
        f"the {what} is larger than the limit of {limit:,} bytes",
        "body_too_large",
        limit=limit,
    )


def decode(body: bytes, encoding: str, limit: int) -> bytes:
    """Decode a gzip (``gzip``, ``x-gzip``) or zlib (``deflate``) body, at most ``limit`` bytes.

    Raises :class:`ServiceError`: 413 when the decoded body would be larger than
    ``limit``, 400 when ``body`` is not valid. Concatenated gzip members are
    read one after the other; ``deflate`` also accepts raw deflate data, which
    some clients send.

    Examples
    --------
    >>> import gzip
    >>> decode(gzip.compress(b"{}"), "gzip", 10)
    b'{}'
    """
    wbits = _ENCODINGS[encoding]
    out = bytearray()
    data = body
    while True:
        decoder = zlib.decompressobj(wbits)
        try:
            out += decoder.decompress(data, limit + 1 - len(out))
        except zlib.error as error:
            if wbits == zlib.MAX_WBITS and not out:
                wbits = -zlib.MAX_WBITS  # raw deflate, no zlib header
                continue
            raise ServiceError.one(
                400, ["body"], f"the {encoding} body does not decode: {error}", "bad_encoding"
            ) from None
        if len(out) > limit or decoder.unconsumed_tail:
            raise _too_large(limit, decoded=True)
        if not decoder.eof:
            raise ServiceError.one(
                400, ["body"], f"the {encoding} body is truncated", "bad_encoding"
            )
        data = decoder.unused_data
        if not data or wbits != _ENCODINGS["gzip"]:
            return bytes(out)


async def _discard(receive: Receive, budget: int) -> None:
    """Receive and drop the rest of a request body, at most ``budget`` bytes."""
    while budget > 0:
        message = await receive()
        if message["type"] != "http.request":
            return
        budget -= len(message.get("body", b""))
        if not message.get("more_body", False):
            return


async def _respond(send: Send, error: ServiceError) -> None:
    body = detail_body(error.detail)
    await send(
        {
            "type": "http.response.start",
            "status": error.status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(body)).encode()),
                # the rest of the body is not read: the connection cannot be reused
                (b"connection", b"close"),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})


class BodyLimit:
    """Refuse request bodies over ``limit`` bytes (raw or decoded) before the app reads them.

    ``on_error(route, type)`` is told of every refusal (the service counts them).
    """

    def __init__(
        self,
        app: ASGIApp,
        limit: int,
        on_error: Callable[[str, str], None] | None = None,
    ) -> None:
        self.app = app
        self.limit = limit
        self.on_error = on_error

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        try:
            body, scope = await self._read(scope, receive)
        except ServiceError as error:
            if self.on_error is not None:
                self.on_error(route_label(scope["path"]), error.kind)
            await _respond(send, error)
            return
        if body is None:  # the client went away
            return
        sent = False

        async def replay() -> Message:
            nonlocal sent
            if not sent:
                sent = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()  # later calls wait for the disconnect

        await self.app(scope, replay, send)

    def _worth_draining(self, scope: Scope) -> bool:
        """Whether to read and drop the rest of a refused body (see the module docstring)."""
        headers = Headers(scope=scope)
        if headers.get("expect", "").lower() == "100-continue":
            return False  # the client waits for a go-ahead: it has sent nothing
        length = headers.get("content-length", "")
        return not length.isdigit() or int(length) <= self.limit + DRAIN_BYTES

    async def _read(self, scope: Scope, receive: Receive) -> tuple[bytes | None, Scope]:
        headers = Headers(scope=scope)
        encoding = headers.get("content-encoding", "").strip().lower()
        if encoding not in _IDENTITY and encoding not in _ENCODINGS:
            raise ServiceError.one(
                415,
                ["header", "content-encoding"],
                f"unsupported Content-Encoding {encoding!r}: use gzip or deflate, or none",
                "unsupported_encoding",
            )
        length = headers.get("content-length")
        if length is not None and length.isdigit() and int(length) > self.limit:
            if self._worth_draining(scope):
                await _discard(receive, DRAIN_BYTES)
            raise _too_large(self.limit)  # refused without keeping a byte
        chunks: list[bytes] = []
        size = 0
        while True:
            message = await receive()
            if message["type"] == "http.disconnect":
                return None, scope
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > self.limit:
                if message.get("more_body", False) and self._worth_draining(scope):
                    await _discard(receive, DRAIN_BYTES)
                raise _too_large(self.limit)
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        if encoding in _IDENTITY:
            return body, scope
        decoded = decode(body, encoding, self.limit)
        raw: list[tuple[bytes, bytes]] = [
            (name, value)
            for name, value in scope["headers"]
            if name not in (b"content-encoding", b"content-length")
        ]
        raw.append((b"content-length", str(len(decoded)).encode()))
        return decoded, {**scope, "headers": raw}


class RequestMetrics:
    """Count and time every HTTP request by route and status."""

    def __init__(self, app: ASGIApp, metrics: Metrics) -> None:
        self.app = app
        self.metrics = metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = time.perf_counter()
        status = 500  # unless a response starts

        async def record_status(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = message["status"]
            await send(message)

        try:
            await self.app(scope, receive, record_status)
        finally:
            route = route_label(scope["path"])
            self.metrics.requests.labels(route, scope["method"], str(status)).inc()
            self.metrics.latency.labels(route).observe(time.perf_counter() - started)
