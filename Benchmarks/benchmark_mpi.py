"""The Volume Grid Sampler distributed over MPI processes: wall time and peak memory per process.

Run under ParaView's own MPI engine, every process running this script
(pvbatch --symmetric), once per process count:

  for n in 1 2 4; do
    mpiexec --oversubscribe -np $n pvbatch --symmetric Benchmarks/benchmark_mpi.py \\
        [--plugin build/lib/paraview-5.11/plugins/Leaven/Leaven.so] [--meshes DIR] [--particles 1e6 1e7]
  done

Setting: the dragon normalised and scaled x12 (the paper's Table 1), simple
cubic lattice, r chosen for about the requested number of particles (r = 0.02
gives 1.42 million). Each process times UpdatePipeline() of its own piece (the
mesh read, the conversion, its slab's sampling and VTK output) and reports its
particle count, its peak resident memory (getrusage) and the bytes per
particle of its output, one row per process.
"""

import argparse
import os
import resource
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
PARTICLES_AT_002 = 1.4195e6  # the dragon x12 at r = 0.02, simple cubic


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plugin", default=os.path.join(
        SOURCE, "build", "lib", "paraview-5.11", "plugins", "Leaven", "Leaven.so"))
    parser.add_argument("--meshes", default=os.path.join(os.path.dirname(SOURCE), "shared", "meshes"))
    parser.add_argument("--particles", type=float, nargs="+", default=[1e6, 1e7])
    arguments = parser.parse_args()

    from paraview import servermanager, simple
    from vtkmodules.vtkParallelCore import vtkMultiProcessController

    controller = vtkMultiProcessController.GetGlobalController()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    simple.LoadPlugin(arguments.plugin, remote=False, ns=vars(simple))
    mesh = os.path.join(arguments.meshes, "dragon.obj")
    if not os.path.isfile(mesh):
        if rank == 0:
            print("benchmark_mpi: no dragon.obj in %s; nothing to measure (pass --meshes)" % arguments.meshes)
        return 0
    if rank == 0:
        print("Volume Grid Sampler, dragon x12, simple cubic, %d process(es)\n" % ranks)
        print("| particles asked | r | process | seconds | particles | peak MiB | output bytes / particle |")
        print("|---|---|---|---|---|---|---|")
    for wanted in arguments.particles:
        radius = 0.02 * (PARTICLES_AT_002 / wanted) ** (1.0 / 3.0)
        reader = simple.OpenDataFile(mesh)
        sampler = simple.VolumeGridSampler(Input=reader, NormalizeMesh=1, Scale=[12, 12, 12], Radius=radius,
                                           OutputFrame="Prepared")
        controller.Barrier()
        start = time.perf_counter()
        sampler.UpdatePipeline()
        seconds = time.perf_counter() - start
        output = sampler.GetClientSideObject().GetOutputDataObject(0)
        count = output.GetNumberOfPoints()
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB -> MiB
        per_particle = output.GetActualMemorySize() * 1024.0 / count if count else 0.0
        row = "| %.0e | %.5f | %d of %d | %.2f | %d | %.0f | %.1f |" % (
            wanted, radius, rank, ranks, seconds, count, peak, per_particle)
        # One row per process, in rank order (each prints its own line).
        for turn in range(ranks):
            controller.Barrier()
            if turn == rank:
                print(row)
                sys.stdout.flush()
        simple.Delete(sampler)
        simple.Delete(reader)
        del sampler, reader, output
    return 0


if __name__ == "__main__":
    main()  # no sys.exit(): pvbatch finalizes MPI after the script ends
