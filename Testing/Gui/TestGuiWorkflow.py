"""Plays LeavenGuiWorkflow.xml in the paraview GUI (under xvfb-run, settings
not read: -dr) and checks the state it saves: what a user gets by clicking
through the menus, the Properties panel and the input dialog.

- the Surface Sampler's MinimumDistance is 0.02 (the Properties panel showed
  it: 0.02 of the sphere's diameter), its output is shown as spheres of
  diameter Spacing, coloured by Normals (component Z), the sphere hidden;
- the Volume Blue Noise Sampler's Input is the big sphere and its Obstacles the
  small one (picked in the input dialog), Radius 0.02, shown as spheres
  coloured by their SPH Volume;
- the QtTesting checks in the XML passed (the dialog opened on Input, the
  representation and colour toolbars showed Point Gaussian and Normals).

Usage: python3 TestGuiWorkflow.py <xvfb-run> <paraview> <events.xml> <plugin dir> <output dir>
"""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET

xvfb_run, paraview, events, plugin_dir, output = sys.argv[1:6]
state_path = os.path.join(output, "LeavenGuiWorkflow.pvsm")
if os.path.exists(state_path):
    os.remove(state_path)

environment = dict(os.environ, PV_PLUGIN_PATH=plugin_dir)
run = subprocess.run([xvfb_run, "-a", "-n", "377", "-s", "-screen 0 1280x1024x24", paraview, "-dr",
                      "--test-script=" + events, "--test-directory=" + output, "--exit"],
                     env=environment, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=240)
print(run.stdout)
problems = []


def check(condition, message):
    if not condition:
        problems.append(message)


check(run.returncode == 0 and "Success =  true" in run.stdout, "the GUI events failed (exit %d)" % run.returncode)
check(os.path.isfile(state_path), "no state saved")
if os.path.isfile(state_path):
    state = ET.parse(state_path).getroot().find("ServerManagerState")
    proxies = {p.get("id"): p for p in state.iter("Proxy")}

    def values(proxy, name):
        for prop in proxy.findall("Property"):
            if prop.get("name") == name:
                return [e.get("value") for e in prop.findall("Element")] + [e.get("value") for e in prop.findall("Proxy")]
        return []

    def of_type(group, xml_type):
        return [p for p in proxies.values() if p.get("group") == group and p.get("type") == xml_type]

    def display(source):
        shown = [p for p in of_type("representations", "GeometryRepresentation")
                 if values(p, "Input") == [source.get("id")]]
        return shown[0] if len(shown) == 1 else None

    # The pipeline's spheres: those registered as sources (a proxy list's prototypes are not).
    registered = {item.get("id") for collection in state.iter("ProxyCollection")
                  if collection.get("name") == "sources" for item in collection.iter("Item")}
    spheres = [p for p in of_type("sources", "SphereSource") if p.get("id") in registered]
    radii = sorted(((float(values(p, "Radius")[0]), p) for p in spheres), key=lambda pair: pair[0])
    check(len(radii) == 2, "expected the two spheres, found %d" % len(radii))
    surface = of_type("filters", "LeavenSurfaceSampler")
    noise = of_type("filters", "LeavenVolumeBlueNoiseSampler")
    check(len(surface) == 1 and len(noise) == 1, "expected one Surface and one Volume Blue Noise Sampler")
    if len(radii) == 2 and len(surface) == 1 and len(noise) == 1:
        (small_radius, small), (big_radius, big) = radii
        surface, noise = surface[0], noise[0]
        check(small_radius == 0.2 and big_radius == 0.5, "sphere radii %s, %s" % (small_radius, big_radius))
        check(values(surface, "Input") == [big.get("id")], "Surface Sampler's input")
        check(float(values(surface, "MinimumDistance")[0]) == 0.02,
              "MinimumDistance %s, expected 0.02" % values(surface, "MinimumDistance"))
        check(values(noise, "Input") == [big.get("id")], "blue noise Input: %s" % values(noise, "Input"))
        check(values(noise, "Obstacles") == [small.get("id")], "blue noise Obstacles: %s" % values(noise, "Obstacles"))
        check(float(values(noise, "Radius")[0]) == 0.02, "blue noise Radius %s" % values(noise, "Radius"))
        for name, sampler, colour in (("Surface Sampler", surface, "Normals"), ("Volume Blue Noise Sampler", noise, "Volume")):
            shown = display(sampler)
            check(shown is not None, "%s has no display" % name)
            if shown is None:
                continue
            check(values(shown, "Visibility") == ["1"], "%s is not visible" % name)
            check(values(shown, "Representation") == ["Point Gaussian"], "%s: %s" % (name, values(shown, "Representation")))
            check(values(shown, "ShaderPreset") == ["1"], "%s shader %s (1 = Sphere)" % (name, values(shown, "ShaderPreset")))
            check(values(shown, "ScaleByArray") == ["1"] and values(shown, "UseScaleFunction") == ["0"],
                  "%s: scaled by the array, no scale function" % name)
            check(values(shown, "SetScaleArray")[-1] == "Spacing", "%s scale array %s" % (name, values(shown, "SetScaleArray")))
            check(float(values(shown, "GaussianRadius")[0]) == 0.5, "%s GaussianRadius" % name)
            check(values(shown, "ColorArrayName")[-1] == colour,
                  "%s coloured by %s, expected %r" % (name, values(shown, "ColorArrayName"), colour))
        mesh_display = display(big)
        check(mesh_display is not None and values(mesh_display, "Visibility") == ["0"],
              "the sampled sphere is hidden after Apply")

if problems:
    print("LEAVEN-GUI-FAILED: " + "; ".join(problems))
    sys.exit(1)
print("LEAVEN-GUI-OK: the workflow's state is as expected")
