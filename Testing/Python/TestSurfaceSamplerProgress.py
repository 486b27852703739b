"""pvpython: progress events and abort of leaven.vtkSurfaceSampler.

- ProgressEvent fires several times, with non-decreasing values in [0, 1],
  ending at 1;
- an observer that sets AbortExecute during the run stops it: the output is
  empty, no error is reported, and fewer progress events arrive;
- the output information carries vtkAlgorithm.ABORTED; VTK 9.2 leaves
  AbortExecute set (the caller clears it), and once it is cleared the next
  Update() gives the full result.
"""

import sys

from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
from vtkmodules.vtkFiltersSources import vtkSphereSource

import leaven

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


sphere = vtkSphereSource()
sphere.SetThetaResolution(64)
sphere.SetPhiResolution(32)

sampler = leaven.vtkSurfaceSampler()
sampler.SetInputConnection(sphere.GetOutputPort())
sampler.SetMinimumDistance(0.015)

errors = []
sampler.AddObserver(vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))

# --- progress -----------------------------------------------------------------
progress = []
tag = sampler.AddObserver(vtkCommand.ProgressEvent, lambda obj, event: progress.append(obj.GetProgress()))
sampler.Update()
sampler.RemoveObserver(tag)
full = sampler.GetOutput().GetNumberOfPoints()
check(full > 500, "expected a full sampling, got %d points" % full)
inner = [p for p in progress if 0.0 < p < 1.0]
check(len(set(inner)) >= 3, "expected at least 3 distinct intermediate progress values, got %s" % progress)
check(all(0.0 <= p <= 1.0 for p in progress), "progress outside [0, 1]: %s" % progress)
check(all(a <= b for a, b in zip(progress, progress[1:])), "progress must not decrease: %s" % progress)
check(progress and progress[-1] == 1.0, "progress must end at 1: %s" % progress)

# --- abort ------------------------------------------------------------------------
aborted_progress = []


def abort_midway(obj, event):
    aborted_progress.append(obj.GetProgress())
    if obj.GetProgress() >= 0.2:
        obj.SetAbortExecute(1)


sampler.SetSeed(1)  # a new run
tag = sampler.AddObserver(vtkCommand.ProgressEvent, abort_midway)
sampler.Update()
sampler.RemoveObserver(tag)
check(sampler.GetOutput().GetNumberOfPoints() == 0,
      "an aborted run must leave an empty output, got %d points" % sampler.GetOutput().GetNumberOfPoints())
check(not errors, "an abort is not an error")
check(sampler.GetOutputInformation(0).Get(vtkAlgorithm.ABORTED()) == 1,
      "the output information must say the run was aborted")
check(len([p for p in aborted_progress if 0.2 <= p < 1.0]) <= 1,
      "the run must stop at the first progress report after the abort: %s" % aborted_progress)

# --- after an abort, clearing the flag (which modifies the filter) runs again ------
check(sampler.GetAbortExecute() == 1, "VTK 9.2 keeps AbortExecute set after the abort")
sampler.SetAbortExecute(0)
sampler.Update()
again = sampler.GetOutput().GetNumberOfPoints()
check(again > 500, "the run after an abort must give a full sampling, got %d" % again)
check(not errors, "no error after the abort either")

exit_on_failures()
print("progress test passed: %d progress events, %d samples" % (len(progress), full))
