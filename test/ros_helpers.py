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


def set_parameters(node, target_node, params, timeout=10.0):
    """Call target_node's set_parameters service; returns the SetParametersResult list."""
    from rcl_interfaces.srv import SetParameters
    client = node.create_client(SetParameters, f'/{target_node}/set_parameters')
    assert spin_until(node, lambda: client.service_is_ready(), timeout), 'no param service'
    future = client.call_async(SetParameters.Request(
        parameters=[p.to_parameter_msg() for p in params]))
    assert spin_until(node, future.done, timeout)
    node.destroy_client(client)
    return future.result().results


def get_parameter(node, target_node, name, timeout=10.0):
    """Call target_node's get_parameters service for one parameter; returns its value."""
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python
    client = node.create_client(GetParameters, f'/{target_node}/get_parameters')
    assert spin_until(node, lambda: client.service_is_ready(), timeout)
    future = client.call_async(GetParameters.Request(names=[name]))
    assert spin_until(node, future.done, timeout)
    node.destroy_client(client)
    return parameter_value_to_python(future.result().values[0])
