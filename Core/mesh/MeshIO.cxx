#include "mesh/MeshIO.h"

#include "support/Errors.h"

#include <fstream>
#include <sstream>

namespace leaven {

namespace {

void addPolygon(TriangleMesh& mesh, const std::vector<long long>& poly, const std::string& path) {
  const long long n = static_cast<long long>(mesh.vertices.size());
  for (long long v : poly)
    if (v < 0 || v >= n)
      throw InvalidInput(path + ": a face refers to vertex " + std::to_string(v) + " of " + std::to_string(n));
  for (std::size_t k = 1; k + 1 < poly.size(); ++k)
    mesh.triangles.push_back({static_cast<std::int32_t>(poly[0]), static_cast<std::int32_t>(poly[k]),
                              static_cast<std::int32_t>(poly[k + 1])});
}

TriangleMesh readObj(std::istream& in, const std::string& path) {
  TriangleMesh mesh;
  std::string line, tag;
  std::vector<long long> poly;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    if (!(s >> tag))
      continue;
    if (tag == "v") {
      Vec3 p;
      if (!(s >> p.x() >> p.y() >> p.z()))
        throw InvalidInput(path + ": malformed vertex line: " + line);
      mesh.vertices.push_back(p);
    } else if (tag == "f") {
      poly.clear();
      std::string item;
      while (s >> item) {
        long long v = std::stoll(item.substr(0, item.find('/')));
        poly.push_back(v < 0 ? static_cast<long long>(mesh.vertices.size()) + v : v - 1);
      }
      addPolygon(mesh, poly, path);
    }
  }
  return mesh;
}

TriangleMesh readOff(std::istream& in, const std::string& path) {
  std::string header;
  in >> header;
  if (header.size() < 3 || header.substr(header.size() - 3) != "OFF")
    throw InvalidInput(path + ": not an OFF file");
  std::size_t nv = 0, nf = 0, ne = 0;
  if (!(in >> nv >> nf >> ne))
    throw InvalidInput(path + ": malformed OFF header");
  TriangleMesh mesh;
  mesh.vertices.resize(nv);
  for (Vec3& p : mesh.vertices)
    if (!(in >> p.x() >> p.y() >> p.z()))
      throw InvalidInput(path + ": truncated vertex list");
  std::vector<long long> poly;
  std::string rest;
  for (std::size_t f = 0; f < nf; ++f) {
    std::size_t k = 0;
    if (!(in >> k))
      throw InvalidInput(path + ": truncated face list");
    poly.resize(k);
    for (auto& v : poly)
      in >> v;
    std::getline(in, rest); // optional colour
    addPolygon(mesh, poly, path);
  }
  return mesh;
}

} // namespace

TriangleMesh readMesh(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InvalidInput("cannot open mesh file '" + path + "'");
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  TriangleMesh mesh = (ext == "off" || ext == "OFF") ? readOff(in, path) : readObj(in, path);
  if (mesh.triangles.empty())
    throw InvalidInput(path + ": the file holds no triangle");
  return mesh;
}

} // namespace leaven
