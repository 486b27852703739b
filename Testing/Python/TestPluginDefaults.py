"""pvpython: every filter of the Leaven plugin against its C++ class.

For each proxy of the "filters" group whose class is a Leaven class, the XML
defaults equal the C++ defaults (a fresh leaven.<class>(), that is the core's
defaults), every property is documented, the XML's setters exist and the
filter is in the Leaven menu (LeavenProxyChecks.check_proxy); the filters
that prepare a mesh have the shared preparation properties. A filter added
to the plugin is covered without editing this test; the expected list below
makes sure none disappears.

Usage: pvpython TestPluginDefaults.py <path to Leaven.so>
"""

import sys

from paraview import servermanager
from paraview.simple import LoadPlugin

import leaven
from LeavenProxyChecks import check_proxy, leaven_filter_proxies

from LeavenTestChecks import check, exit_on_failures  # noqa: E402


LoadPlugin(sys.argv[1], remote=False, ns=globals())

proxies = leaven_filter_proxies()
classes = {cls for _, cls in proxies}
for required in ("vtkSurfaceSampler", "vtkSignedDistanceField", "vtkSamplingQuality"):
    check(required in classes, "the plugin has no proxy for %s (found %s)" % (required, sorted(classes)))

manager = servermanager.ProxyManager()
for name, cls in proxies:
    smproxy = manager.NewProxy("filters", name)
    check(smproxy is not None, "cannot create the proxy %s" % name)
    if smproxy is None:
        continue
    vtk_object = getattr(leaven, cls)()
    names = check_proxy(smproxy, vtk_object, check, name)
    # The filters that prepare a mesh (vtkLeavenAlgorithm); Sampling Quality takes particles.
    if isinstance(vtk_object, leaven.vtkLeavenAlgorithm):
        check({"NormalizeMesh", "Scale", "OutputFrame"} <= names,
              "%s lacks the shared mesh-preparation properties: %s" % (name, sorted(names)))
    print("%s (%s): %d properties checked" % (name, cls, len(names)))

exit_on_failures()
print("plugin defaults test passed for %d filters" % len(proxies))
