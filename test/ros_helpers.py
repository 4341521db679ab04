"""Helpers for driving nodes under test from an rclpy node in the test process, and for
finding the processes of a walk (its process tree, from /proc)."""


def spin_until(node, predicate, timeout=20.0):
    """Spin `node` until `predicate()` is true; False on timeout."""
    import time

    import rclpy
    executor = rclpy.executors.SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    deadline = time.monotonic() + timeout
    try:
        while not predicate():
            if time.monotonic() > deadline:
                return False
            executor.spin_once(timeout_sec=0.02)
        return True
    finally:
        executor.remove_node(node)


def wait_for_subscribers(node, publishers, timeout=20.0):
    """Spin until every publisher has at least one matched subscription."""
    return spin_until(node, lambda: all(p.get_subscription_count() > 0 for p in publishers),
                      timeout)


def call_service(node, client, request, timeout=10.0, resend_after=3.0):
    """Call a service; the result of the first answer, or AssertionError after `timeout`.

    The request is sent again every `resend_after` seconds without an answer: a service is
    'ready' once its request topic is matched, but a response sent before the client's
    response reader is matched is lost (seen here on a loaded machine right after a node
    started). Only for idempotent requests (parameter get/set with the same values).
    """
    import time
    assert spin_until(node, lambda: client.service_is_ready(), timeout), 'no service'
    deadline = time.monotonic() + timeout
    futures = []
    while time.monotonic() < deadline:
        futures.append(client.call_async(request))
        wait = min(resend_after, deadline - time.monotonic())
        if spin_until(node, lambda: any(f.done() for f in futures), max(wait, 0.0)):
            return next(f for f in futures if f.done()).result()
    raise AssertionError(f'no answer from {client.srv_name} within {timeout} s '
                         f'({len(futures)} requests sent)')


def set_parameters(node, target_node, params, timeout=10.0):
    """Call target_node's set_parameters service; returns the SetParametersResult list."""
    from rcl_interfaces.srv import SetParameters
    client = node.create_client(SetParameters, f'/{target_node}/set_parameters')
    try:
        return call_service(node, client, SetParameters.Request(
            parameters=[p.to_parameter_msg() for p in params]), timeout).results
    finally:
        node.destroy_client(client)


def get_parameter(node, target_node, name, timeout=10.0):
    """Call target_node's get_parameters service for one parameter; returns its value."""
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python
    client = node.create_client(GetParameters, f'/{target_node}/get_parameters')
    try:
        result = call_service(node, client, GetParameters.Request(names=[name]), timeout)
    finally:
        node.destroy_client(client)
    return parameter_value_to_python(result.values[0])


# ----------------------------------------------------------------------------- processes

#: The four nodes scripts/walk starts (the recorder only with a bag).
NODE_EXECUTABLES = ('recorder_node', 'cpg_node', 'posture_controller_node', 'biped_sim_node')


def descendants(pid):
    """Process ids of every descendant of `pid` (from /proc).

    A snapshot: take it while the tree is up (a process whose parent exited is re-parented
    and no longer a descendant), e.g. once a walk shows progress.
    """
    from pathlib import Path
    children = {}
    for stat in Path('/proc').glob('[0-9]*/stat'):
        try:
            parent = int(stat.read_text().rsplit(')', 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(parent, []).append(int(stat.parent.name))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def processes_running(pids, executable):
    """The pids among `pids` running the installed `executable` (scripts/run execs into it)."""
    from pathlib import Path
    found = []
    for pid in pids:
        try:
            argv = Path(f'/proc/{pid}/cmdline').read_bytes().split(b'\0')
        except OSError:
            continue
        if len(argv) > 1 and argv[1].decode(errors='replace').endswith('/' + executable):
            found.append(pid)
    return found


def alive(pids):
    """The pids among `pids` whose process still runs (an exited one not yet reaped, a
    zombie, counts as gone)."""
    from pathlib import Path
    found = []
    for pid in pids:
        try:
            state = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0]
        except (OSError, IndexError):
            continue
        if state not in ('Z', 'X'):
            found.append(pid)
    return found


def left_running(pids, timeout=20.0):
    """Wait up to `timeout` s for every process of `pids` to end; those still running."""
    import time
    deadline = time.monotonic() + timeout
    while alive(pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return alive(pids)


def watch_descendants(proc, timeout):
    """Wait for `proc` (a Popen) to exit, noting every descendant seen meanwhile.

    Polled every 50 ms: returns {pid: set of the NODE_EXECUTABLES it was seen running}
    (empty for the other descendants), for a run too short to snapshot by hand. After
    `timeout` s: SIGINT (scripts/walk then stops its nodes), and TimeoutExpired.
    """
    import signal
    import subprocess
    import time
    seen = {}
    deadline = time.monotonic() + timeout
    while proc.poll() is None:
        if time.monotonic() > deadline:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(60)
            except subprocess.TimeoutExpired:
                proc.kill()
            raise subprocess.TimeoutExpired(proc.args, timeout)
        pids = descendants(proc.pid)
        for pid in pids:
            seen.setdefault(pid, set())
        for executable in NODE_EXECUTABLES:
            for pid in processes_running(pids, executable):
                seen[pid].add(executable)
        time.sleep(0.05)
    return seen
