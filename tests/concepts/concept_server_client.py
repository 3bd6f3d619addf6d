"""A concept server on a freshly trained tiny memory, in its own process, with rclpy clients."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
from ros_helpers import wait_until


def image_msg(array: np.ndarray, encoding: str = "rgb8"):
    from sensor_msgs.msg import Image

    height, width = array.shape[:2]
    return Image(height=height, width=width, encoding=encoding, step=width * 3, data=array.tobytes())


READ_ONLY_SERVICES = frozenset({"list", "classify", "history"})


@dataclass
class ConceptServerClient:
    memory: Path
    process: object
    call: Callable


def start_concept_server(start_node, ros_context, ros_executor, tmp_path: Path, model: str, services: dict,
                         *parameters: str) -> ConceptServerClient:
    """services: {short name: (srv type, service name)}; `call(short name, request)` answers within 30 s.
    A read-only request unanswered after 10 s is sent again: DDS can drop a request sent before the
    server has matched the client's reply reader; a teach, forget or revert is sent once."""
    import torch
    from rclpy.node import Node

    from hiviscont.concepts.memories import train_memory
    from hiviscont.concepts.training import load_config

    torch.set_num_threads(1)
    memory = train_memory("house", (model,), load_config("tiny"), tmp_path / "mem", ["green_curve_block"],
                          progress=False)[model]
    arguments = ["-p", f"memory_path:={memory}", "-p", f"model:={model}"]
    for parameter in parameters:
        arguments += ["-p", parameter]
    process = start_node("hiviscont_concepts", "concept_server", "--ros-args", *arguments)
    node = Node(f"{model}_concept_probe", context=ros_context)
    ros_executor.add_node(node)
    clients = {name: node.create_client(kind, service) for name, (kind, service) in services.items()}
    for name, client in clients.items():
        assert client.wait_for_service(timeout_sec=60.0), f"{name} missing\n{process.output()}"

    def call(name, request):
        sends = 3 if name in READ_ONLY_SERVICES else 1
        for attempt in range(sends):
            future = clients[name].call_async(request)
            try:
                wait_until(future.done, 30.0 / sends, what=f"{name}\n{process.output()}")
                return future.result()
            except AssertionError:
                clients[name].remove_pending_request(future)
                if attempt == sends - 1:
                    raise

    return ConceptServerClient(memory, process, call)
