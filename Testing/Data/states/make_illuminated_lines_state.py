"""Writes IlluminatedLinesTwoDatasets.pvsm, the state file that TestIlluminatedLinesOldState
loads: two line datasets in one view as Illuminated Shadowed Lines, saved with the properties of
Plugin/IlluminatedShadowedLines.xml as it was before the view-wide shadow map (commit 5f587d1~1),
when each representation drew its own map and the two datasets did not shadow each other.

No property of that XML was added, removed or renamed since (5f587d1 and d48342f changed only
<Documentation>), so a state saved by today's build is the state the old build saved; this
script checks that claim against `git show 5f587d1~1:Plugin/IlluminatedShadowedLines.xml`
before it writes the file, and refuses otherwise.

  pvpython make_illuminated_lines_state.py --plugin <DTIFibers.so> --output-dir <dir>
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "Python"))

import numpy as np  # noqa: E402

import dtitest  # noqa: E402
import linetest  # noqa: E402

OLD = "5f587d1~1"
XML = "Plugin/IlluminatedShadowedLines.xml"


def property_names(xml_text):
    """Names of the representation's properties in a server-manager XML."""
    return set(re.findall(r'<\w+Property\s+name="(\w+)"', xml_text))


root = os.path.join(HERE, "..", "..", "..")
old_xml = subprocess.check_output(["git", "-C", root, "show", "%s:%s" % (OLD, XML)], text=True)
new_xml = open(os.path.join(root, XML)).read()
if property_names(old_xml) != property_names(new_xml):
    sys.exit("the representation's properties changed since %s: %s; this fixture would not be "
             "an old state file" % (OLD, sorted(property_names(old_xml) ^ property_names(new_xml))))

simple = dtitest.load_plugin()
alpha = np.radians(30)
height = 5.0
shadow_x = -height * np.tan(alpha)
far = linetest.polylines([linetest.line((shadow_x - 10, 0, 0), (shadow_x + 10, 0, 0), 81)])
near = linetest.polylines([linetest.line((0, -10, height), (0, 10, height), 81)])
simple.RenameSource("FarLine", far)
simple.RenameSource("NearLine", near)
v = linetest.view((600, 600))
linetest.camera(v, (0, 0, 100), parallel_scale=12.0)
style = dict(LineWidth=6, Ambient=0.2, Diffuse=0.8, Specular=0.0, EnableShadows=1,
             ShadowMapSize=1024, ShadowStrength=1.0, LightMode="Fixed in World",
             LightDirection=[float(np.sin(alpha)), 0.0, float(np.cos(alpha))])
for source in (far, near):
    linetest.show_lines(source, v, **style)
simple.Render(v)
path = os.path.join(dtitest.args().output_dir, "IlluminatedLinesTwoDatasets.pvsm")
simple.SaveState(path)
saved = set(re.findall(r'<Property name="(\w+)" id="\d+\.(\w+)"', open(path).read()))
print("wrote %s (%d properties); the representation's XML has the same %d property names as "
      "at %s" % (path, len(saved), len(property_names(old_xml)), OLD))
