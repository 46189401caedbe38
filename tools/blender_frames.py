"""Brings bubblesim frames into Blender, headless (issue #21, docs/rendering.md): each frame file
is imported as a volume object, each region's level set meshed with a Volume to Mesh modifier
(threshold 0), and every mesh's vertex count and enclosed volume printed as one JSON line;
optionally a PNG per frame rendered with Cycles.

    blender -b --factory-startup --python-exit-code 1 --python tools/blender_frames.py -- \
        FRAME.vdb [FRAME.vdb ...]
        [--grids bubble,liquid] [--render DIR] [--samples 16] [--size 480x360]

--grids picks the level sets to mesh (default: every float grid but `surface`; `surface` when
the frames have no per-region grids). Scenes written with output.up_axis "z" stand upright in
Blender. Printed lines start with "bubblesim-mesh " followed by JSON:
{"file", "grid", "vertices", "volume"} (volume in the frames' world units, by the divergence
theorem over the evaluated mesh).
"""
import argparse
import json
import math
import os
import sys

import bmesh
import bpy
import mathutils


def arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="blender_frames.py", description=__doc__.splitlines()[0])
    parser.add_argument("frames", nargs="+")
    parser.add_argument("--grids", default="", help="comma-separated grid names to mesh")
    parser.add_argument("--render", default="", help="folder for one PNG per frame (Cycles)")
    parser.add_argument("--samples", type=int, default=16)
    parser.add_argument("--size", default="480x360")
    return parser.parse_args(argv)


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)


def import_volume(path):
    """The frame as a volume object, its grids loaded."""
    before = set(bpy.data.objects)
    bpy.ops.object.volume_import(filepath=os.path.abspath(path))
    volume = next(o for o in bpy.data.objects if o not in before)
    volume.data.grids.load()
    return volume


def chosen_grids(volume, wanted):
    floats = [g.name for g in volume.data.grids if g.data_type == "FLOAT"]
    if wanted:
        missing = [name for name in wanted if name not in floats]
        if missing:
            raise SystemExit(f"blender_frames: {volume.data.filepath} has no grid {missing[0]!r} "
                             f"(float grids: {', '.join(floats)})")
        return wanted
    regions = [name for name in floats if name != "surface"]
    return regions or ["surface"]


def mesh_of(volume, grid):
    """A mesh object whose Volume to Mesh modifier meshes `grid` at level 0 on the grid's voxels."""
    mesh = bpy.data.meshes.new(grid)
    obj = bpy.data.objects.new(grid, mesh)
    bpy.context.scene.collection.objects.link(obj)
    modifier = obj.modifiers.new("volume_to_mesh", "VOLUME_TO_MESH")
    modifier.object = volume
    modifier.grid_name = grid
    modifier.threshold = 0.0
    modifier.resolution_mode = "GRID"
    return obj


def measured(obj):
    """(vertex count, enclosed volume) of the object's evaluated mesh, in world space."""
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bm.transform(obj.matrix_world)
    result = (len(bm.verts), abs(bm.calc_volume(signed=True)))
    bm.free()
    evaluated.to_mesh_clear()
    return result


def render(meshes, out, samples, size):
    """One Cycles PNG of the meshes: a glass-like material, a sun, a camera framing them."""
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.samples = samples
    scene.cycles.device = "CPU"
    scene.cycles.use_denoising = False  # Debian's Blender is built without OpenImageDenoise
    width, height = (int(v) for v in size.split("x"))
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.filepath = out
    material = bpy.data.materials.new("bubble")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    bsdf = nodes.new("ShaderNodeBsdfPrincipled")
    bsdf.inputs["Base Color"].default_value = (0.6, 0.8, 1.0, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.1
    output = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(bsdf.outputs["BSDF"], output.inputs["Surface"])
    corners = []
    for obj in meshes:
        obj.data.materials.clear()
        obj.data.materials.append(material)
        corners += [obj.matrix_world @ mathutils.Vector(c) for c in obj.evaluated_get(
            bpy.context.evaluated_depsgraph_get()).bound_box]
    lo = mathutils.Vector([min(c[a] for c in corners) for a in range(3)])
    hi = mathutils.Vector([max(c[a] for c in corners) for a in range(3)])
    centre, reach = (lo + hi) / 2, max((hi - lo).length, 1e-6)
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    camera.location = centre + mathutils.Vector((0.0, -1.6 * reach, 0.6 * reach))
    camera.rotation_euler = (centre - camera.location).to_track_quat("-Z", "Y").to_euler()
    scene.camera = camera
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.rotation_euler = (math.radians(40), 0.0, math.radians(30))
    scene.collection.objects.link(sun)
    bpy.ops.render.render(write_still=True)


def main():
    args = arguments()
    wanted = [g for g in args.grids.split(",") if g]
    if args.render:
        os.makedirs(args.render, exist_ok=True)
    for path in args.frames:
        clear_scene()
        volume = import_volume(path)
        meshes = []
        for grid in chosen_grids(volume, wanted):
            obj = mesh_of(volume, grid)
            vertices, enclosed = measured(obj)
            print("bubblesim-mesh " + json.dumps({"file": path, "grid": grid, "vertices": vertices,
                                                  "volume": enclosed}), flush=True)
            meshes.append(obj)
        volume.hide_render = True
        if args.render:
            name = os.path.splitext(os.path.basename(path))[0] + ".png"
            render(meshes, os.path.join(args.render, name), args.samples, args.size)
            print(f"bubblesim-render {os.path.join(args.render, name)}", flush=True)


main()
