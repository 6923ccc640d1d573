"""Renders a julia4d mesh (.ply with vertex colours) in Blender, headless, to a PNG:

  blender -b --factory-startup --python scripts/blender-render-mesh.py -- MESH.ply OUT.png [WIDTH HEIGHT SAMPLES]

Cycles on the CPU; the camera looks down +y with z up (julia4d mesh's axes: the julia4d camera's
view), a key light from the upper left, a soft sky. Made docs/export-blender.png.
"""
import math
import sys

import bpy
from mathutils import Vector

args = sys.argv[sys.argv.index("--") + 1:]
mesh_path, out_path = args[0], args[1]
width, height, samples = (int(a) for a in (args[2:5] if len(args) >= 5 else (640, 400, 48)))

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_mesh.ply(filepath=mesh_path)
ob = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = ob
bpy.ops.object.shade_smooth()

# The vertex colours (sRGB bytes, the studio look's albedo) as the base colour.
mat = bpy.data.materials.new("julia4d")
mat.use_nodes = True
nodes = mat.node_tree.nodes
bsdf = nodes["Principled BSDF"]
attr = nodes.new("ShaderNodeVertexColor")
attr.layer_name = "Col"
mat.node_tree.links.new(attr.outputs["Color"], bsdf.inputs["Base Color"])
bsdf.inputs["Roughness"].default_value = 0.35
ob.data.materials.append(mat)

# Frame the object: a camera on -y looking at its centre.
corners = [ob.matrix_world @ Vector(c) for c in ob.bound_box]
centre = sum(corners, Vector()) / 8
size = max((max(c[i] for c in corners) - min(c[i] for c in corners)) for i in range(3))
cam_data = bpy.data.cameras.new("camera")
cam_data.lens = 50
cam = bpy.data.objects.new("camera", cam_data)
bpy.context.scene.collection.objects.link(cam)
cam.location = centre + Vector((0.35 * size, -1.9 * size, 0.45 * size))
direction = centre - cam.location
cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
bpy.context.scene.camera = cam

sun_data = bpy.data.lights.new("key", "SUN")
sun_data.energy = 3.5
sun_data.angle = math.radians(3)
sun = bpy.data.objects.new("key", sun_data)
sun.rotation_euler = (math.radians(50), math.radians(-30), math.radians(-25))
bpy.context.scene.collection.objects.link(sun)

world = bpy.data.worlds.new("world")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.02, 0.022, 0.03, 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
bpy.context.scene.world = world

scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = samples
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.resolution_percentage = 100
scene.view_settings.view_transform = "Filmic"
scene.render.image_settings.file_format = "PNG"
scene.render.filepath = out_path
bpy.ops.render.render(write_still=True)
