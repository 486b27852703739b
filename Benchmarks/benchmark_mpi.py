"""The distributed samplers over MPI processes: wall time and peak memory per process.

Run under ParaView's own MPI engine, every process running this script
(pvbatch --symmetric), once per process count and sampler:

  for n in 1 2 4; do
    mpiexec --oversubscribe -np $n pvbatch --symmetric Benchmarks/benchmark_mpi.py \\
        [--sampler grid|surface|bluenoise] [--plugin build/lib/paraview-5.11/plugins/Leaven/Leaven.so] [--meshes DIR] \\
        [--particles 1e6 1e7]
  done

Volume Grid Sampler (--sampler grid, the default): the dragon normalised and
scaled x12 (the paper's Table 1), simple cubic lattice, r chosen for about the
requested number of particles (r = 0.02 gives 1.42 million).

Surface Sampler (--sampler surface): the dragon normalised (area 1.734), the
Euclidean norm with the fill, d chosen for about the requested number of
samples (d = 0.004 gives 75513; default 1e6 samples). Its rows add the
process's exchange: steps, megabytes sent, and samples received from the
other processes (ghosts).

Volume Blue Noise Sampler (--sampler bluenoise): the dragon normalised and
scaled x12, r chosen for about the requested number of particles (r = 0.04
gives 129648; default 1e6), with the fill, without relaxation (with it every
process samples everything). Its rows add the exchange, as the surface's.

Each process times UpdatePipeline() of its own piece (the mesh read, the
conversion, its slab's sampling and VTK output) and reports its particle
count, its peak resident memory (getrusage: the process's peak so far, so run
one sampler per invocation and read the first row of a size) and the bytes per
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
SAMPLES_AT_0004 = 75513  # the normalised dragon's surface at d = 0.004
BLUE_NOISE_AT_004 = 129648  # the dragon x12 at r = 0.04, blue noise with the fill


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plugin", default=os.path.join(
        SOURCE, "build", "lib", "paraview-5.11", "plugins", "Leaven", "Leaven.so"))
    parser.add_argument("--meshes", default=os.path.join(os.path.dirname(SOURCE), "shared", "meshes"))
    parser.add_argument("--sampler", choices=("grid", "surface", "bluenoise"), default="grid")
    parser.add_argument("--threads", type=int, default=0, help="NumberOfThreads of each process (0: all)")
    parser.add_argument("--particles", type=float, nargs="+", default=None,
                        help="particles (grid: default 1e6 1e7; bluenoise: 1e6) or samples (surface: 1e6) asked for")
    arguments = parser.parse_args()
    if arguments.particles is None:
        arguments.particles = [1e6, 1e7] if arguments.sampler == "grid" else [1e6]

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
    surface = arguments.sampler == "surface"
    bluenoise = arguments.sampler == "bluenoise"
    if rank == 0:
        if bluenoise:
            print("Volume Blue Noise Sampler, dragon x12, with the fill, %d process(es), threads %d\n"
                  % (ranks, arguments.threads))
            print("| particles asked | r | process | seconds | particles | peak MiB | output bytes / particle "
                  "| trials s | fill s | exchange steps | MB sent | ghosts received |")
            print("|---|---|---|---|---|---|---|---|---|---|---|---|")
        elif surface:
            print("Surface Sampler, dragon normalised, Euclidean norm with the fill, %d process(es), threads %d\n"
                  % (ranks, arguments.threads))
            print("| samples asked | d | process | seconds | samples | peak MiB | output bytes / sample "
                  "| trials s | fill s | exchange steps | MB sent | ghosts received |")
            print("|---|---|---|---|---|---|---|---|---|---|---|---|")
        else:
            print("Volume Grid Sampler, dragon x12, simple cubic, %d process(es)\n" % ranks)
            print("| particles asked | r | process | seconds | particles | peak MiB | output bytes / particle |")
            print("|---|---|---|---|---|---|---|")
    for wanted in arguments.particles:
        reader = simple.OpenDataFile(mesh)
        if bluenoise:
            length = 0.04 * (BLUE_NOISE_AT_004 / wanted) ** (1.0 / 3.0)
            sampler = simple.VolumeBlueNoiseSampler(Input=reader, NormalizeMesh=1, Scale=[12, 12, 12], Radius=length,
                                                    OutputFrame="Prepared", NumberOfThreads=arguments.threads)
        elif surface:
            length = 0.004 * (SAMPLES_AT_0004 / wanted) ** 0.5
            sampler = simple.SurfaceSampler(Input=reader, NormalizeMesh=1, MinimumDistance=length,
                                            OutputFrame="Prepared", NumberOfThreads=arguments.threads)
        else:
            length = 0.02 * (PARTICLES_AT_002 / wanted) ** (1.0 / 3.0)
            sampler = simple.VolumeGridSampler(Input=reader, NormalizeMesh=1, Scale=[12, 12, 12], Radius=length,
                                               OutputFrame="Prepared", NumberOfThreads=arguments.threads)
        controller.Barrier()
        start = time.perf_counter()
        sampler.UpdatePipeline()
        seconds = time.perf_counter() - start
        output = sampler.GetClientSideObject().GetOutputDataObject(0)
        count = output.GetNumberOfPoints()
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB -> MiB
        per_particle = output.GetActualMemorySize() * 1024.0 / count if count else 0.0
        row = "| %.0e | %.5f | %d of %d | %.2f | %d | %.0f | %.1f |" % (
            wanted, length, rank, ranks, seconds, count, peak, per_particle)
        if surface or bluenoise:
            fd = output.GetFieldData()
            field = lambda name: fd.GetArray(name).GetValue(0) if fd.GetArray(name) else 0  # noqa: E731
            ghosts = field("GhostParticles") if bluenoise else field("GhostSamples")
            row += " %.2f | %.2f | %d | %.2f | %d |" % (field("SecondsTrials"), field("SecondsFill"), field("ExchangeSteps"),
                                                      field("ExchangeBytes") / 1e6, ghosts)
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
