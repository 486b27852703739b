"""A pvpython client driving a 2-process pvserver: the grid sampler's slabs are the serial output.

Starts `mpiexec -np 2 pvserver` on a free port, connects, loads the plugin on
the server, samples a Sphere() there with the Volume Grid Sampler, fetches
each server process's piece and checks that, in process order, they equal a
serial run made here in the client (positions and the Volume array).

Usage: pvpython TestVolumeGridSamplerPvserver.py <Leaven.so> <mpiexec> <pvserver>
"""

import os
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np

RADIUS = 0.015
plugin, mpiexec, pvserver = sys.argv[1:4]

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


port = free_port()
log = tempfile.TemporaryFile("w+")
# pvpython is an MPI singleton itself: its Open MPI and PMIx variables would
# make mpiexec believe it runs inside this job.
environment = {k: v for k, v in os.environ.items()
               if not (k.startswith(("OMPI_", "PMIX_", "OPAL_")) and not k.startswith("OMPI_ALLOW_RUN_AS_ROOT"))}
server = subprocess.Popen([mpiexec, "--oversubscribe", "-np", "2", pvserver, "--server-port=%d" % port],
                          stdout=log, stderr=subprocess.STDOUT, env=environment)
try:
    # pvserver prints "Accepting connection(s)" once it listens.
    deadline = time.time() + 120
    while time.time() < deadline and server.poll() is None:
        log.seek(0)
        if "Accepting connection" in log.read():
            break
        time.sleep(0.2)
    check(server.poll() is None, "pvserver did not start")

    from paraview import servermanager
    from paraview.simple import Connect, Disconnect, LoadPlugin, Sphere
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkFiltersSources import vtkSphereSource

    import leaven

    connection = Connect("localhost", port)
    check(connection is not None, "could not connect to pvserver on port %d" % port)
    # On both sides, as ParaView's client does: the server runs the filter,
    # the client needs the plugin's server-manager classes for its proxies.
    LoadPlugin(plugin, remote=False, ns=globals())
    LoadPlugin(plugin, remote=True, ns=globals())
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    check(ranks == 2, "the server has %d processes, expected 2" % ranks)

    sampler = VolumeGridSampler(Input=Sphere(ThetaResolution=48, PhiResolution=24), Radius=RADIUS)  # noqa: F821
    sampler.UpdatePipeline()
    pieces = [servermanager.Fetch(sampler, rank) for rank in range(ranks)]
    counts = [p.GetNumberOfPoints() for p in pieces]

    sphere = vtkSphereSource()
    sphere.SetThetaResolution(48)
    sphere.SetPhiResolution(24)
    serial_filter = leaven.vtkVolumeGridSampler()
    serial_filter.SetInputConnection(sphere.GetOutputPort())
    serial_filter.SetRadius(RADIUS)
    serial_filter.Update()
    serial = serial_filter.GetOutput()

    check(all(0 < n < serial.GetNumberOfPoints() for n in counts),
          "each server process samples its slab only: %s of %d" % (counts, serial.GetNumberOfPoints()))
    union = np.concatenate([vtk_to_numpy(p.GetPoints().GetData()) for p in pieces])
    check(np.array_equal(union, vtk_to_numpy(serial.GetPoints().GetData())),
          "the server's slabs in process order must equal the serial positions")
    volumes = np.concatenate([vtk_to_numpy(p.GetPointData().GetArray("Volume")) for p in pieces])
    check(np.array_equal(volumes, vtk_to_numpy(serial.GetPointData().GetArray("Volume"))),
          "the server's Volume arrays must equal the serial one")
    Disconnect()
    print("pvserver on %d processes: %s particles, %d in the serial run" % (ranks, counts, serial.GetNumberOfPoints()))
finally:
    log.close()
    server.terminate()
    try:
        server.wait(timeout=30)
    except subprocess.TimeoutExpired:
        server.kill()

exit_on_failures()
print("pvserver test passed")
