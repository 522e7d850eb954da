"""The HTTP side of `hatp serve`: a FastAPI application in the server process, and the pool
of worker processes it hands the planning to (docs/service.md).

The server process reads no plan itself: it bounds the request's size, picks a worker and
waits for it without blocking its event loop, so `/health`, `/domains` and other requests are
answered while a worker searches. A request goes to a free worker that has its program warm
(an answer: the worker that asked the question, if it is free), else to the free worker its
key hashes to, else to any free worker, and waits for one only if none is free: a busy
worker's warm program is not worth a wait, and the free worker grounds the program and
keeps it too.
"""

from __future__ import annotations

import asyncio
import hashlib
import json
import multiprocessing
import time
import uuid
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from typing import Optional

from fastapi import FastAPI, Request
from fastapi.openapi.utils import get_openapi
from fastapi.responses import JSONResponse, Response

from .request import REQUEST, AnswerRequest, PlanRequest, RequestError, read

# the largest request body read (bytes); a larger one is refused with 413
DEFAULT_MAX_BODY = 1 << 20
# questions kept for /answer, the oldest forgotten first
MAX_QUESTIONS = 10_000


class ServeError(Exception):
    """The server cannot start: its address is taken, or a worker could not load the domains."""


class Worker:
    """One worker process and the pipe to it; used by one request at a time."""

    def __init__(self, index: int, config: dict):
        self.index = index
        self.config = config
        self.start()

    def start(self) -> None:
        from . import worker
        ctx = multiprocessing.get_context("spawn")
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(target=worker.main, name=f"hatp-serve-worker-{self.index}",
                                   args=(child, self.config["domains"],
                                         self.config["max_time_limit"], self.config["cache_size"]),
                                   daemon=True)
        self.process.start()
        child.close()
        self.ready = False

    def wait_ready(self) -> None:
        """Block until the worker has loaded and warmed up its domains."""
        kind, message = self.conn.recv()
        if kind != "ready":
            raise ServeError(f"worker {self.index} failed to start: {message}")
        self.ready = True

    async def call(self, job: tuple, executor) -> tuple:
        """Send a job and wait for its reply on the event loop (the pipe's descriptor
        watched, no thread in between); a worker found gone is started again (in `executor`:
        it takes seconds) and the reply is a 500."""
        loop = asyncio.get_running_loop()
        try:
            self.conn.send(job)
            readable = loop.create_future()
            fd = self.conn.fileno()
            loop.add_reader(fd, lambda: readable.done() or readable.set_result(None))
            try:
                await readable
            finally:
                loop.remove_reader(fd)
            return self.conn.recv()
        except (EOFError, OSError):
            return await loop.run_in_executor(executor, self._restarted)

    def _restarted(self) -> tuple:
        code = self.process.exitcode
        self.process.join(1)
        self.start()
        self.wait_ready()
        return (500, json.dumps({"error": f"{REQUEST}:1:1: error: the worker planning this "
                                          f"request stopped (exit code {code}); it was not "
                                          f"planned"}), None)

    def stop(self, timeout: float) -> None:
        try:
            self.conn.send(("stop",))
        except (OSError, ValueError):
            pass
        self.process.join(timeout)
        if self.process.is_alive():
            self.process.kill()
            self.process.join(1)
        self.conn.close()


class Pool:
    """The workers, which of them are free, and which programs each has warm (as the
    server saw them pass: the requests' keys, as many as a worker keeps)."""

    def __init__(self, workers: list[Worker], cache_size: int):
        self.workers = workers
        self.free: set[int] = set(range(len(workers)))
        self.changed: Optional[asyncio.Condition] = None
        # for restarting a worker that died (it blocks until the new one is warm)
        self.executor = ThreadPoolExecutor(max_workers=len(workers), thread_name_prefix="hatp-serve")
        self.served = 0
        self.cache_size = cache_size
        self.held: list[OrderedDict] = [OrderedDict() for _ in workers]

    def _pick(self, key: Optional[str], preferred: Optional[int]) -> int:
        """A free worker: the preferred one, else one that has the program warm, else the
        one the key hashes to, else any."""
        if preferred in self.free:
            return preferred
        if key is not None:
            warm = [i for i in sorted(self.free) if key in self.held[i]]
            if warm:
                return warm[0]
            hashed = int(hashlib.blake2b(key.encode(), digest_size=4).hexdigest(), 16) % len(self.workers)
            if hashed in self.free:
                return hashed
        return min(self.free)

    async def run(self, job: tuple, key: Optional[str], preferred: Optional[int] = None) -> tuple[int, tuple]:
        """The job's reply from a free worker (`_pick`), waiting for one if none is free.
        The exchange with the worker runs as a task of its own, shielded: should the request
        be cancelled, the worker's reply is still read and the worker freed, so that no
        later job reads this one's reply."""
        if self.changed is None:
            self.changed = asyncio.Condition()
        async with self.changed:
            await self.changed.wait_for(lambda: bool(self.free))
            index = self._pick(key, preferred)
            self.free.discard(index)
        exchange = asyncio.ensure_future(self._exchange(index, job, key))
        return index, await asyncio.shield(exchange)

    async def _exchange(self, index: int, job: tuple, key: Optional[str]) -> tuple:
        try:
            return await self.workers[index].call(job, self.executor)
        finally:
            async with self.changed:
                self.free.add(index)
                self.served += 1
                if key is not None:
                    held = self.held[index]
                    held[key] = True
                    held.move_to_end(key)
                    while len(held) > self.cache_size:
                        held.popitem(last=False)
                self.changed.notify_all()

    def stop(self, timeout: float) -> None:
        for w in self.workers:
            w.stop(timeout)
        self.executor.shutdown(wait=False)


def _error(status: int, text: str) -> JSONResponse:
    return JSONResponse(status_code=status, content={"error": text})


def create_app(pool: Pool, domains_info: list[dict], max_body: int = DEFAULT_MAX_BODY,
               max_time_limit: float = 60.0) -> FastAPI:
    """The application: POST /plan, POST /answer, GET /health, GET /domains, and the OpenAPI
    description at /openapi.json (pages at /docs)."""
    app = FastAPI(title="HATP-ASP planning service", version="1",
                  description="Human-aware HTN planning with belief management over HTTP "
                              "(docs/service.md). A plan is the JSON of `hatp solve --format "
                              "json` (docs/plan.schema.json); every error is "
                              "`{\"error\": \"<request>:LINE:COL: error: MESSAGE\"}`.")
    questions: "OrderedDict[str, tuple[int, dict]]" = OrderedDict()
    started = time.time()
    names = [d["name"] for d in domains_info]

    async def body_of(request: Request) -> bytes:
        length = request.headers.get("content-length")
        if length is not None and length.isdigit() and int(length) > max_body:
            raise RequestError(413, 1, 1, f"the request is {length} bytes: at most {max_body}")
        chunks, size = [], 0
        async for chunk in request.stream():
            size += len(chunk)
            if size > max_body:
                raise RequestError(413, 1, 1, f"the request is more than {max_body} bytes")
            chunks.append(chunk)
        return b"".join(chunks)

    def reply(index: int, status: int, text: str, context: Optional[dict]) -> Response:
        headers = {}
        if status == 200:
            plan_id = uuid.uuid4().hex
            headers["Plan-Id"] = plan_id
            if context is not None:
                questions[plan_id] = (index, context)
                while len(questions) > MAX_QUESTIONS:
                    questions.popitem(last=False)
        return Response(content=text, status_code=status, media_type="application/json",
                        headers=headers)

    def key_of(body: bytes) -> Optional[str]:
        """What names the request's warm program, as the workers key it (roughly: the same
        request written otherwise only costs a program more)."""
        try:
            data = json.loads(body)
            return json.dumps({k: v for k, v in data.items() if k != "time_limit"}, sort_keys=True)
        except (ValueError, AttributeError, TypeError):
            return None

    plan_schema = _schema(PlanRequest)
    answer_schema = _schema(AnswerRequest)
    plan_responses = {
        200: {"description": "the plan, as `hatp solve --format json` (docs/plan.schema.json); "
                             "its id in the Plan-Id header",
              "content": {"application/json": {"schema": {"type": "object"}}}},
        400: {"description": "not a JSON request"}, 404: {"description": "unknown domain or question id"},
        413: {"description": "the request is too large"},
        422: {"description": "a request the domain refuses (unknown object, wrong type, ...)"},
    }

    @app.post("/plan", responses=plan_responses, openapi_extra={"requestBody": {
        "required": True, "content": {"application/json": {"schema": plan_schema}}}})
    async def plan(request: Request) -> Response:
        """Plan for a loaded domain in the state the request gives."""
        try:
            body = await body_of(request)
        except RequestError as err:
            return _error(err.status, err.text)
        index, (status, text, context) = await pool.run(("plan", body), key_of(body))
        return reply(index, status, text, context)

    @app.post("/answer", responses=plan_responses, openapi_extra={"requestBody": {
        "required": True, "content": {"application/json": {"schema": answer_schema}}}})
    async def answer(request: Request) -> Response:
        """The answer to the question of an earlier response, planned again in the program
        that asked, as `hatp run` does."""
        try:
            body = await body_of(request)
            answer, located = read(body, AnswerRequest)
            if answer.id not in questions:
                raise RequestError(404, *located.places[("id",)],
                                   f"no question has the id {answer.id!r} (a response "
                                   f"whose report is QUESTION gives it in its Plan-Id header)")
        except RequestError as err:
            return _error(err.status, err.text)
        index, context = questions[answer.id]
        worker, (status, text, new_context) = await pool.run(("answer", body, context),
                                                             key_of(context["request"]), index)
        return reply(worker, status, text, new_context)

    @app.get("/health")
    async def health() -> dict:
        """Whether the service is up, and how busy."""
        return {"status": "ok", "workers": len(pool.workers), "busy": len(pool.workers) - len(pool.free),
                "served": pool.served, "domains": names, "uptime_s": round(time.time() - started, 3),
                "max_time_limit": max_time_limit}

    @app.get("/domains")
    async def domains() -> list:
        """The loaded domains: agents, tasks, and the statements a request may set."""
        return domains_info

    def openapi() -> dict:
        if app.openapi_schema is None:
            schema = get_openapi(title=app.title, version=app.version,
                                 description=app.description, routes=app.routes)
            components = schema.setdefault("components", {}).setdefault("schemas", {})
            for model in (PlanRequest, AnswerRequest):
                for name, sub in model.model_json_schema(
                        ref_template="#/components/schemas/{model}").get("$defs", {}).items():
                    components[name] = sub
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi
    return app


def _schema(model) -> dict:
    schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
    schema.pop("$defs", None)
    return schema


def domain_info(name: str, domain) -> dict:
    """What /domains tells of a domain."""
    from ..model import AGENT
    dynamic, static = [], []
    for o in domain.objects:
        for a in domain.attributes_of(o.type):
            entry = f"{o.name}.{a.name}"
            (static if a.static else dynamic).append(entry)
    tasks = [{"name": m.name, "parameters": [f"{p.type} {p.name}" for p in m.params],
              "kind": "method"} for m in domain.methods]
    tasks += [{"name": a.name, "parameters": [f"{p.type} {p.name}" for p in a.params],
               "kind": "action"} for a in domain.actions]
    problem = [f"{t.task}({', '.join(str(_arg(x)) for x in t.args)})"
               for t in (domain.problem.tasks if domain.problem else ())]
    return {"name": name, "source": domain.source, "myself": domain.myself,
            "agents": [o.name for o in domain.objects if o.type == AGENT],
            "objects": {o.name: o.type for o in domain.objects},
            "tasks": tasks, "problem_tasks": problem,
            "social_rules": [r.name for r in domain.social_rules],
            "dynamic": dynamic, "static": static,
            "settable": "initial statements about any of these variables, for one agent "
                        "(E(A).a = v;) or every agent (E.a = v;); with replace, the domain's "
                        "statements about the dynamic ones are dropped and the static ones kept"}


def _arg(term) -> str:
    return getattr(term, "name", term)


def listening_socket(host: str, port: int):
    """The server's socket, bound and listening; ServeError if the address is taken."""
    import socket
    # IPPROTO_TCP named, not 0: asyncio sets TCP_NODELAY on the connections only of a socket
    # whose protocol says TCP, and without it a response's header and body, written apart,
    # wait for the client's delayed acknowledgement: 40 ms more on every request of a
    # kept-alive connection
    sock = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_STREAM,
                         socket.IPPROTO_TCP)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(128)
    except OSError as err:
        sock.close()
        raise ServeError(f"cannot listen on {host}:{port}: {err.strerror or err}") from None
    return sock


def serve(domains: dict, host: str, port: int, workers: int, max_time_limit: float,
          cache_size: int, max_body: int, domains_info: list[dict], echo) -> None:
    """Start the workers, wait until they are warm, then serve until SIGTERM or SIGINT; the
    responses in flight are finished first, then the workers stopped."""
    import uvicorn
    config = {"domains": domains, "max_time_limit": max_time_limit, "cache_size": cache_size}
    sock = listening_socket(host, port)
    bound = sock.getsockname()[1]
    pool_workers = [Worker(i, config) for i in range(workers)]
    try:
        for w in pool_workers:
            w.wait_ready()
    except BaseException:
        for w in pool_workers:
            w.stop(1)
        sock.close()
        raise
    pool = Pool(pool_workers, cache_size)
    app = create_app(pool, domains_info, max_body=max_body, max_time_limit=max_time_limit)
    server = uvicorn.Server(uvicorn.Config(
        app, log_level="warning", access_log=False, lifespan="off",
        timeout_graceful_shutdown=max_time_limit + 10))
    echo(f"hatp serve: {len(domains)} domain(s), {workers} worker(s), listening on "
         f"http://{host}:{bound}")
    # uvicorn takes SIGTERM and SIGINT while it serves, finishes the responses in flight,
    # then raises the signal again under the handler it found: this one, so that the
    # workers are stopped below and the command ends with exit code 0
    import signal
    signal.signal(signal.SIGTERM, lambda _signum, _frame: None)
    try:
        server.run(sockets=[sock])
    finally:
        pool.stop(5.0)
        sock.close()
        echo("hatp serve: stopped")
