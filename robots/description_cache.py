"""Robot descriptions from ``example-robot-data``, converted once into the cache so Drake can read them.

The PyPI package ``example-robot-data`` ships real URDFs (Baxter's
``baxter_description``, Kinova's ``kinova_description``) with COLLADA
meshes, which Drake does not read. :func:`convert_description` copies a
description into ``cache_root()/robots/<name>``, converts its meshes to OBJ
with the MIT manipulation course's ``MakeDrakeCompatibleModel`` (trimesh
and pycollada underneath), gives every converted mesh normals and its
material (:func:`lighten_obj`), lets the robot rewrite the converted URDF,
and moves the result into place in one rename, so an interrupted conversion
never leaves a half-built model behind.
"""

from __future__ import annotations

import contextlib
import importlib.metadata
import io
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Callable

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from ..cache import cache_root

PACKAGE = "example-robot-data"
MAX_FACES = 8000
"""A single-material mesh with more triangles than this is decimated (Baxter's pedestal alone has 75k)."""


class DescriptionError(RuntimeError):
    """A robot description could not be found or converted."""


def source_description(description: Path, required: Path, robot: str) -> Path:
    """Where ``example-robot-data`` put ``description`` (its cmeel prefix in site-packages), checked to hold
    ``required`` (a path inside it); ``robot`` names what needs it in the error."""
    try:
        dist = importlib.metadata.distribution(PACKAGE)
    except importlib.metadata.PackageNotFoundError:
        raise DescriptionError(f"the {robot} model needs the package {PACKAGE}: pip install {PACKAGE}") from None
    path = Path(dist.locate_file(Path("cmeel.prefix") / "share" / PACKAGE / description))
    if not (path / required).exists():
        raise DescriptionError(f"{PACKAGE} is installed but {path / required} is missing")
    return path


def cached_model_dir(name: str) -> Path:
    """The cache folder of converted model ``name`` (its version in the name)."""
    return cache_root() / "robots" / name


def convert_description(name: str, source: Path, description: Path, urdf: str, mesh_glob: str,
                        rewrite: Callable[[ET.ElementTree], ET.ElementTree], out_name: str) -> Path:
    """The converted URDF ``out_name`` beside ``urdf`` (a path inside ``description``), built on first use:
    the description copied from ``source``, meshes converted, those matching ``mesh_glob`` lightened, and
    the converted URDF passed through ``rewrite``."""
    target = cached_model_dir(name)
    out = target / PACKAGE / description / Path(urdf).with_name(out_name)
    if out.exists():
        return out
    from manipulation.make_drake_compatible_model import MakeDrakeCompatibleModel

    staging = target.with_name(target.name + ".partial")
    shutil.rmtree(staging, ignore_errors=True)
    shutil.copytree(source, staging / PACKAGE / description)
    original = staging / PACKAGE / description / urdf
    converted = original.with_name(original.stem + "_drake.urdf")
    parser = Parser(MultibodyPlant(0.0))
    parser.package_map().Add(PACKAGE, str(staging / PACKAGE))
    with contextlib.redirect_stdout(io.StringIO()):  # it prints a line per converted mesh
        MakeDrakeCompatibleModel(str(original), str(converted), parser.package_map())
    for mesh in (staging / PACKAGE / description / "meshes").rglob(mesh_glob):
        lighten_obj(mesh)
    rewrite(ET.parse(converted)).write(converted.with_name(out_name))
    shutil.rmtree(target, ignore_errors=True)
    staging.rename(target)
    return out


def lighten_obj(path: Path, max_faces: int = MAX_FACES) -> None:
    """Rewrite a converted OBJ with vertex normals (Drake's VTK renderer refuses meshes without) and its
    material; a single-material mesh over ``max_faces`` triangles is decimated first (quadric decimation,
    open3d), so Meshcat and its replays stay light."""
    import open3d as o3d
    import trimesh

    mesh = trimesh.load(path, force="mesh", process=False)
    single = not isinstance(trimesh.load(path, process=False), trimesh.Scene)
    if single and len(mesh.faces) > max_faces:
        material = getattr(mesh.visual, "material", None)
        o3d_mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(mesh.vertices),
                                             o3d.utility.Vector3iVector(mesh.faces))
        o3d_mesh = o3d_mesh.merge_close_vertices(1e-7).simplify_quadric_decimation(max_faces)
        o3d_mesh = o3d_mesh.remove_unreferenced_vertices()
        mesh = trimesh.Trimesh(np.asarray(o3d_mesh.vertices), np.asarray(o3d_mesh.triangles), process=False)
        if material is not None:
            mesh.visual = trimesh.visual.TextureVisuals(material=material)
    text, files = trimesh.exchange.obj.export_obj(mesh, include_normals=True, include_texture=True,
                                                  return_texture=True, mtl_name=f"{path.stem}.mtl")
    path.write_text(text)
    for name, data in files.items():
        (path.parent / name).write_bytes(data)
