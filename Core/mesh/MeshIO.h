#pragma once
/// \file MeshIO.h
/// Minimal readers for Wavefront OBJ and OFF triangle meshes, for the core's
/// tests and benchmark programs (the VTK filters use VTK's own readers).
/// Polygons are fan-triangulated; texture and normal indices are ignored.

#include "mesh/TriangleMesh.h"

#include <string>

namespace leaven {

/// Reads an .obj or .off file, chosen by extension. \throw InvalidInput when
/// the file is missing, unreadable, or holds no triangle.
TriangleMesh readMesh(const std::string& path);

} // namespace leaven
