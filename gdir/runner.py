"""A cell server for local Snakemake runs: one Python with gdir and numpy imported, a fork per cell.

Most cells take well under a second, and a fresh ``gdir run`` process spends about 0.2 s of CPU
before the first step: the interpreter, gdir's modules and numpy (which alone is half of it).
The Snakemake rule ``cell`` runs ``python -m gdir.runner run CELL ...`` instead: a client that
imports nothing but :mod:`socket`; when the workflow's server is up (``GDIR_CELL_SERVER`` names
its Unix socket) the server forks a child that runs ``gdir run CELL ...`` exactly as the command
line would, and the client relays its output and exit code.  Without a server (a cluster job, a
run with ``--use-conda``, a dry run) the client runs ``gdir run`` itself: the same code, the same
JSON (``gdir.cli``; written atomically by :func:`gdir.results.write_json_atomic`).

A child is a fork of a server that never ran a cell, so it starts from freshly imported modules,
as a new process would.  The server forks from its only thread (no lock can be held in a child),
kills a child whose client went away (Snakemake stopped the job: Ctrl-C, ``--keep-going`` off),
and exits when the Snakemake process that started it is gone (even after a SIGKILL).

This module is not one of a cell's code dependencies (``gdir.cell.cell_modules``): it changes how
a cell is launched, not what it computes.
"""

from __future__ import annotations

import json
import os
import selectors
import signal
import socket
import sys

#: The environment variable that names the server's socket.
ENV = "GDIR_CELL_SERVER"
_EXIT = b"\0exit "


# --- client ------------------------------------------------------------------------------------


def client(argv: list[str]) -> int:
    """``gdir <argv>`` through the server when one is up, else in this process."""
    path = os.environ.get(ENV)
    conn = None
    if path:
        conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            conn.connect(path)
        except OSError:
            conn.close()
            conn = None
    if conn is None:
        from gdir.cli import main

        return main(argv)
    conn.sendall(json.dumps({"argv": argv, "cwd": os.getcwd()}).encode() + b"\n")
    received = bytearray()
    while chunk := conn.recv(65536):
        received += chunk
    conn.close()
    body, sep, code = bytes(received).rpartition(_EXIT)
    if not sep:  # the server went away mid-cell
        sys.stdout.buffer.write(received)
        print("gdir: error: the cell server stopped before the cell finished", file=sys.stderr)
        return 1
    sys.stdout.buffer.write(body)
    sys.stdout.flush()
    return int(code)


# --- server ------------------------------------------------------------------------------------


def _preimport() -> None:
    """Everything a discrete or continuous cell imports (not gymnasium or torch: classic
    environments and PPO import those in the child, as a process of their own would)."""
    import numpy  # noqa: F401
    import numpy.random  # noqa: F401

    import gdir.agents.go_explore
    import gdir.agents.replay
    import gdir.agents.tabular
    import gdir.cli
    import gdir.compute
    import gdir.envs
    import gdir.envs.hanoi
    import gdir.envs.maze
    import gdir.envs.nim
    import gdir.evaluate
    import gdir.provenance
    import gdir.results  # noqa: F401


def _child(conn: socket.socket, request: dict, inherited: list[int]) -> None:
    """In the forked child: run ``gdir <argv>`` with stdout and stderr on the connection."""
    code = 1
    try:
        for fd in inherited:  # other clients' connections: theirs to close, not ours to hold
            try:
                os.close(fd)
            except OSError:
                pass
        # A stop unwinds (SystemExit), so that an atomic write in progress removes its temporary.
        signal.signal(signal.SIGTERM, _stop_child)
        signal.signal(signal.SIGINT, _stop_child)
        os.chdir(request["cwd"])
        os.dup2(conn.fileno(), 1)
        os.dup2(conn.fileno(), 2)
        from gdir.cli import main

        code = main(list(request["argv"]))
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    except BaseException as exc:  # noqa: BLE001  (the client must hear why)
        print(f"gdir: error: {type(exc).__name__}: {exc}", file=sys.stderr)
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def _stop_child(signum, _frame) -> None:
    raise SystemExit(128 + signum)


def _terminate(*_) -> None:
    raise SystemExit(0)


def serve(path: str, parent: int) -> None:
    """Accept clients on the Unix socket ``path`` until process ``parent`` exits."""
    _preimport()
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(path)
    listener.listen(64)
    sel = selectors.DefaultSelector()
    sel.register(listener, selectors.EVENT_READ, ("accept", None))
    parent_fd = os.pidfd_open(parent)
    sel.register(parent_fd, selectors.EVENT_READ, ("parent", None))
    running: dict[int, tuple[socket.socket, int]] = {}  # child pid -> (connection, pidfd)
    stop = False
    signal.signal(signal.SIGTERM, _terminate)  # Snakemake's onsuccess/onerror: stop, ending running cells
    try:
        while not stop:
            for key, _ in sel.select(timeout=1.0):
                kind, pid = key.data
                if kind == "accept":
                    conn, _ = listener.accept()
                    conn.setblocking(True)
                    line = b""
                    while not line.endswith(b"\n"):
                        chunk = conn.recv(65536)
                        if not chunk:
                            break
                        line += chunk
                    if not line.endswith(b"\n"):
                        conn.close()
                        continue
                    request = json.loads(line)
                    inherited = [listener.fileno(), parent_fd, sel.fileno() if hasattr(sel, "fileno") else -1]
                    inherited += [fd for c, p in running.values() for fd in (c.fileno(), p)]
                    child = os.fork()
                    if child == 0:
                        _child(conn, request, inherited)
                    fd = os.pidfd_open(child)
                    running[child] = (conn, fd)
                    sel.register(fd, selectors.EVENT_READ, ("exit", child))
                    sel.register(conn, selectors.EVENT_READ, ("client", child))
                elif kind == "exit":
                    conn, fd = running.pop(pid)
                    _, status = os.waitpid(pid, 0)
                    code = os.waitstatus_to_exitcode(status)
                    sel.unregister(fd)
                    sel.unregister(conn)
                    os.close(fd)
                    try:
                        conn.sendall(_EXIT + str(code if code >= 0 else 128 - code).encode())
                    except OSError:
                        pass
                    conn.close()
                elif kind == "client":  # the client went away: stop its cell
                    conn, fd = running.pop(pid)
                    os.kill(pid, signal.SIGKILL)
                    os.waitpid(pid, 0)
                    sel.unregister(fd)
                    sel.unregister(conn)
                    os.close(fd)
                    conn.close()
                elif kind == "parent":
                    stop = True
    finally:
        for pid in running:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
        try:
            os.unlink(path)
        except FileNotFoundError:
            pass


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["serve"] and len(argv) == 3:
        serve(argv[1], int(argv[2]))
        return 0
    if argv[:1] == ["run"]:
        return client(argv)
    print("usage: python -m gdir.runner run CELL [gdir run options] | serve SOCKET PARENT_PID", file=sys.stderr)
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
