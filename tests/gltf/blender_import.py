# A GLB imported by Blender's own glTF importer (io_import_scene_gltf2), in batch mode:
#   blender -b --factory-startup --python tests/gltf/blender_import.py -- FILE.glb REPORT.json
# REPORT.json: the importer's version, what the scene holds after the import (objects by type,
# meshes, materials, cameras, lights, armatures, actions), how many objects carry the glTF
# extras sylva_class "tree" / "ground" as custom properties, and the import's seconds. A file
# the importer refuses gives {"error": ...} and exit status 1.
import json
import sys
import time

import addon_utils
import bpy
import numpy

# Debian 12's Blender 3.4.1 importer calls np.bool (gltf2_blender_mesh.py, set_poly_smoothing),
# an alias that Debian 12's numpy 1.24 removed: every mesh import fails with AttributeError.
# The alias is put back (it was exactly the builtin bool) and the report says so.
NUMPY_BOOL_SHIM = "bool" not in numpy.__dict__
if NUMPY_BOOL_SHIM:
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(args) != 2:
    print("usage: blender -b --python blender_import.py -- FILE.glb REPORT.json", file=sys.stderr)
    sys.exit(2)
glb, report_path = args
report = {"blender": bpy.app.version_string, "file": glb, "numpy": numpy.__version__, "numpy_bool_shim": NUMPY_BOOL_SHIM}
default, loaded = addon_utils.check("io_scene_gltf2")
if not loaded:
    addon_utils.enable("io_scene_gltf2", default_set=True)
report["importer"] = ".".join(str(v) for v in next(m.bl_info["version"] for m in addon_utils.modules() if m.__name__ == "io_scene_gltf2"))

# An empty scene first: the factory start-up's cube, camera and light are not the file's.
bpy.ops.wm.read_factory_settings(use_empty=True)
start = time.monotonic()
status = 0
try:
    result = bpy.ops.import_scene.gltf(filepath=glb)
    report["result"] = sorted(result)
    if "FINISHED" not in result:
        report["error"] = "import_scene.gltf returned %s" % sorted(result)
        status = 1
except Exception as e:  # noqa: BLE001 - the importer's own message is the finding
    report["error"] = "%s: %s" % (type(e).__name__, e)
    status = 1
report["import_s"] = time.monotonic() - start

by_type = {}
classes = {}
tree_ids = set()
for obj in bpy.data.objects:
    by_type[obj.type] = by_type.get(obj.type, 0) + 1
    c = obj.get("sylva_class")
    if isinstance(c, str):
        classes[c] = classes.get(c, 0) + 1
    if c == "tree" and isinstance(obj.get("id"), int):
        tree_ids.add(obj.get("id"))
report["tree_ids"] = len(tree_ids)
report["objects"] = len(bpy.data.objects)
report["objects_by_type"] = by_type
report["sylva_class_objects"] = classes
report["meshes"] = len(bpy.data.meshes)
report["mesh_polygons"] = sum(len(m.polygons) for m in bpy.data.meshes)
report["materials"] = sorted(m.name for m in bpy.data.materials)
report["material_blend"] = {m.name: getattr(m, "blend_method", "") for m in bpy.data.materials}
report["images"] = len(bpy.data.images)
report["cameras"] = [{"name": c.name, "type": c.type, "angle_y_deg": c.angle_y * 57.29577951308232, "sensor_fit": c.sensor_fit} for c in bpy.data.cameras]
report["lights"] = [{"name": l.name, "type": l.type} for l in bpy.data.lights]
report["armatures"] = len(bpy.data.armatures)
report["actions"] = len(bpy.data.actions)
report["render_size"] = [bpy.context.scene.render.resolution_x, bpy.context.scene.render.resolution_y]
with open(report_path, "w") as f:
    json.dump(report, f, indent=1)
print("blender_import: %s" % json.dumps({k: report[k] for k in ("objects", "meshes", "sylva_class_objects", "import_s") if k in report}))
sys.exit(status)
