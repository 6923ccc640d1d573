#!/usr/bin/env python3
"""Blender as the real reader of julia4d's exports (ctest: blender_export).

  blender_export.py JULIA4D_BINARY SOURCE_DIR

Writes a mesh of the default scene's slice as PLY, OBJ and STL, the slice as a .vdb volume and a
small EXR with its passes, then runs Blender headless (blender -b) once to read them all:
every mesh imports with the vertex count its file states and no non-manifold edge (bmesh), the
volume loads with its grids "surface" and "density", the EXR opens as a multilayer image
whose compositor Image node offers the passes by name, and Blender's compositor lays an EXR of
image.background: transparent over a plate without adding anything where the rays missed. Exit 77 (skipped, with the reason) where
Blender is not installed.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

BLENDER_SCRIPT = r'''
import bpy, bmesh, json, sys
args = json.loads(sys.argv[sys.argv.index("--") + 1])
out = {}
for path in args["meshes"]:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    if path.endswith(".ply"):
        bpy.ops.import_mesh.ply(filepath=path)
    elif path.endswith(".obj"):
        bpy.ops.wm.obj_import(filepath=path)
    else:
        bpy.ops.import_mesh.stl(filepath=path)
    ob = bpy.context.selected_objects[0]
    bm = bmesh.new()
    bm.from_mesh(ob.data)
    out[path] = {"vertices": len(bm.verts), "faces": len(bm.faces),
                 "non_manifold_edges": sum(1 for e in bm.edges if not e.is_manifold),
                 "attributes": [a.name for a in ob.data.attributes]}
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.object.volume_import(filepath=args["vdb"])
vol = bpy.context.selected_objects[0].data
vol.grids.load()
out["vdb"] = {"grids": [g.name for g in vol.grids], "loaded": vol.grids.is_loaded,
              "classes": [g.data_type for g in vol.grids]}
img = bpy.data.images.load(args["exr"])
scene = bpy.context.scene
scene.use_nodes = True
node = scene.node_tree.nodes.new("CompositorNodeImage")
node.image = img
out["exr"] = {"type": img.type, "outputs": [o.name for o in node.outputs if o.enabled]}
# Blender's compositor lays each EXR over an opaque red plate (Alpha Over, which takes colour as
# premultiplied): a miss's pixel must come out as the plate itself.
out["over"] = {}
for name, path in args["over"].items():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.use_nodes = True
    tree = scene.node_tree
    for n in list(tree.nodes):
        tree.nodes.remove(n)
    src = tree.nodes.new("CompositorNodeImage")
    src.image = bpy.data.images.load(path)
    over = tree.nodes.new("CompositorNodeAlphaOver")
    over.inputs[1].default_value = (1.0, 0.0, 0.0, 1.0)
    tree.links.new(src.outputs["Combined"], over.inputs[2])
    comp = tree.nodes.new("CompositorNodeComposite")
    tree.links.new(over.outputs["Image"], comp.inputs["Image"])
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 1
    scene.render.resolution_x, scene.render.resolution_y = args["size"]
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = path[:-4] + "-over.exr"
    bpy.ops.render.render(write_still=True)
    result = bpy.data.images.load(scene.render.filepath)
    px = result.pixels[:]
    w, h = result.size
    out["over"][name] = px[(h - 1) * w * 4:(h - 1) * w * 4 + 4]  # the top-left pixel, a miss
print("JULIA4D_BLENDER " + json.dumps(out))
'''


def ply_vertices(path):
    with open(path, "rb") as f:
        for line in f:
            if line.startswith(b"element vertex "):
                return int(line.split()[2])
    raise SystemExit(path + ": no vertex count")


def main():
    julia, source = sys.argv[1], sys.argv[2]
    blender = shutil.which("blender")
    if not blender:
        print("SKIPPED: Blender is not installed (apt-get install --no-install-recommends blender, "
              "or scripts/install-deps.sh)")
        return 77
    tmp = tempfile.mkdtemp(prefix="julia4d-blender-")
    try:
        scene = os.path.join(source, "examples", "default.yaml")
        meshes = [os.path.join(tmp, "set." + ext) for ext in ("ply", "obj", "stl")]
        vdb = os.path.join(tmp, "set.vdb")
        exr = os.path.join(tmp, "still.exr")
        over = {"transparent": os.path.join(tmp, "transparent.exr"), "opaque": os.path.join(tmp, "opaque.exr")}
        for path in meshes + [vdb]:
            subprocess.run([julia, "mesh", scene, "-o", path, "--resolution", "64", "-q"], check=True)
        subprocess.run([julia, "render", scene, "-o", exr, "--width", "64", "--height", "36",
                        "--set", "image.samples=1"], check=True)
        for name, path in over.items():
            subprocess.run([julia, "render", scene, "-o", path, "--width", "64", "--height", "36",
                            "--set", "image.samples=4", "--set", "image.background=" + name], check=True)
        run = subprocess.run([blender, "-b", "--factory-startup", "--python-expr", BLENDER_SCRIPT, "--",
                              json.dumps({"meshes": meshes, "vdb": vdb, "exr": exr, "over": over, "size": [64, 36]})],
                             capture_output=True, text=True, timeout=200)
        lines = [l for l in run.stdout.splitlines() if l.startswith("JULIA4D_BLENDER ")]
        if run.returncode != 0 or not lines:
            print(run.stdout[-4000:], run.stderr[-4000:])
            print("FAIL: Blender did not finish the script")
            return 1
        got = json.loads(lines[0][len("JULIA4D_BLENDER "):])
        print(json.dumps(got, indent=1))
        failures = []
        want = ply_vertices(meshes[0])
        for path in meshes:
            m = got[path]
            if m["vertices"] != want:
                failures.append(f"{path}: Blender has {m['vertices']} vertices, the PLY states {want}")
            if m["non_manifold_edges"] != 0:
                failures.append(f"{path}: {m['non_manifold_edges']} non-manifold edges")
            if m["faces"] < 1000:
                failures.append(f"{path}: only {m['faces']} faces")
        if "Col" not in got[meshes[0]]["attributes"]:
            failures.append("the PLY's vertex colours did not import (no Col attribute)")
        if sorted(got["vdb"]["grids"]) != ["density", "surface"]:
            failures.append(f"VDB grids {got['vdb']['grids']}, expected density and surface")
        if got["exr"]["type"] != "MULTILAYER":
            failures.append(f"the EXR opened as {got['exr']['type']}, not MULTILAYER")
        for name in ("Combined", "Alpha", "Depth", "N", "P", "diffuse", "specular", "ao", "shadow", "fog"):
            if name not in got["exr"]["outputs"]:
                failures.append(f"the EXR's Image node has no {name} output: {got['exr']['outputs']}")
        # Transparent: the plate exactly (no background added); opaque: julia4d's background is
        # added onto it (what image.background: transparent is for).
        plate = [1.0, 0.0, 0.0, 1.0]
        if any(abs(a - b) > 1e-6 for a, b in zip(got["over"]["transparent"], plate)):
            failures.append(f"a transparent EXR over a red plate gives {got['over']['transparent']}, not the plate")
        if not got["over"]["opaque"][1] > 0.01:
            failures.append(f"an opaque EXR over a red plate gives {got['over']['opaque']}: its background was expected on it")
        for f in failures:
            print("FAIL: " + f)
        if not failures:
            print("ok: Blender reads the meshes, the volume and the EXR passes")
        return 1 if failures else 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
