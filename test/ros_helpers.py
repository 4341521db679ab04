"""Helpers for driving nodes under test from an rclpy node in the test process."""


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
