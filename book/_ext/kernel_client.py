"""A kernel client for nbclient whose waits cannot oversleep a message that has arrived.

nbclient waits for a cell's reply on the shell channel and for its outputs on the iopub
channel at the same time, each with one long poll of an asyncio zmq socket. The file
descriptor such a poll watches is edge-triggered, and the wake-up can be lost: the reply is
then in the socket while the poll sleeps to its timeout (the cell's whole timeout, 300-600 s
here), after which it finds the message and carries on. Under load this stalled a chapter for
a minute with a 60 s timeout. Here every wait is a series of short polls, and each one that
times out polls the socket itself (pyzmq does this on a timeout), so an arrived message is
read within one slice.

    NotebookClient(nb, **CLIENT_OPTIONS)
"""

from __future__ import annotations

from queue import Empty
from time import monotonic
from typing import Any

from jupyter_client.asynchronous import AsyncKernelClient
from jupyter_client.channels import AsyncZMQSocketChannel
from traitlets import Type
from traitlets.config import Config

SLICE = 0.2  # seconds: the longest a missed wake-up can delay a message


class SlicedChannel(AsyncZMQSocketChannel):
    """A channel whose ``get_msg`` waits in slices of :data:`SLICE` seconds."""

    async def get_msg(self, timeout: float | None = None) -> dict[str, Any]:
        deadline = None if timeout is None else monotonic() + timeout
        while True:
            left = SLICE if deadline is None else max(0.0, deadline - monotonic())
            try:
                return await super().get_msg(timeout=min(SLICE, left))
            except Empty:
                if deadline is not None and monotonic() >= deadline:
                    raise


class SlicedKernelClient(AsyncKernelClient):
    """An asynchronous kernel client whose shell, iopub and control waits are sliced."""

    shell_channel_class = Type(SlicedChannel)  # type: ignore[assignment]
    iopub_channel_class = Type(SlicedChannel)  # type: ignore[assignment]
    control_channel_class = Type(SlicedChannel)  # type: ignore[assignment]


# nbclient hands its config to the kernel manager it creates, which makes the client. After a
# cell's reply nbclient waits only iopub_timeout (4 s by default) for the rest of its outputs
# and then drops them with a log line; here a late output is waited for, and then an error.
CLIENT_OPTIONS = {
    "config": Config({"AsyncKernelManager": {"client_factory": SlicedKernelClient}}),
    "iopub_timeout": 60,
    "raise_on_iopub_timeout": True,
}
