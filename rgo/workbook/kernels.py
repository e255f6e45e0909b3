"""The kernels the build and the tests start talk to their clients over Unix sockets, not TCP ports.

jupyter_client chooses a kernel's five TCP ports by binding port 0 and letting the port go; the kernel binds it a
moment later. A port the system hands to another process in between (a second notebook's kernel under
``make -j2 figures``, a browser's connection, a test worker's JupyterLab) kills the kernel before it answers:
``ZMQError: Address already in use``, then ``Kernel died before replying to kernel_info`` (seen in ``make test``
on two cores, every test of a module's shared kernel failing with it). Sockets named after the kernel's own
connection file cannot be taken by anyone else. Windows has no Unix sockets for ZeroMQ: there the transport stays
TCP.
"""

from __future__ import annotations

import os
import tempfile
import uuid

from jupyter_client.manager import AsyncKernelManager
from traitlets import default

#: the transport the workbook's kernels use: Unix sockets where the system has them
TRANSPORT = "tcp" if os.name == "nt" else "ipc"


class IPCKernelManager(AsyncKernelManager):
    """nbclient's kernel manager (``AsyncKernelManager``) on Unix sockets: its connection file, and the sockets named
    after it, in the temporary folder under a name of their own.

    Pass it where nbclient or papermill take a kernel manager (``kernel_manager_class=``); a configured
    ``connection_file`` or ``ip`` is kept.

    Examples
    --------
    >>> km = IPCKernelManager(kernel_name="python3")
    >>> km.transport == TRANSPORT and (km.transport == "tcp" or km.ip == km.connection_file[:-5] + "-ipc")
    True
    >>> IPCKernelManager().connection_file != IPCKernelManager().connection_file
    True
    """

    @default("transport")
    def _transport_default(self):
        return TRANSPORT

    @default("connection_file")
    def _connection_file_default(self):
        return os.path.join(tempfile.gettempdir(), f"rgo-kernel-{uuid.uuid4().hex}.json")

    @default("ip")
    def _ip_default(self):
        if self.transport == "ipc":
            return os.path.splitext(self.connection_file)[0] + "-ipc"
        return super()._ip_default()
