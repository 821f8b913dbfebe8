#include "sph_ale/stl_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

namespace sph_ale {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw StlError("STL file '" + path + "': " + what);
}

TriangleMesh parse_binary(const std::string& path, const std::string& data) {
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  const std::size_t expected = 84 + static_cast<std::size_t>(count) * 50;
  if (data.size() < expected)
    fail(path, "truncated binary file: header announces " + std::to_string(count) +
                   " facets, " + std::to_string(data.size()) + " bytes present");
  TriangleMesh mesh;
  mesh.triangles.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* rec = data.data() + 84 + static_cast<std::size_t>(t) * 50;
    std::array<Vec3, 3> tri;
    for (int v = 0; v < 3; ++v) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 + 12 * v, 12);
      tri[v] = Vec3(xyz[0], xyz[1], xyz[2]);
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

TriangleMesh parse_ascii(const std::string& path, const std::string& data) {
  std::istringstream in(data);
  std::string word;
  TriangleMesh mesh;
  std::array<Vec3, 3> tri;
  int nv = 0;
  int line_facets = 0;
  while (in >> word) {
    if (word == "vertex") {
      double a, b, c;
      if (!(in >> a >> b >> c))
        fail(path, "malformed vertex in facet " + std::to_string(line_facets + 1));
      if (nv >= 3) fail(path, "facet " + std::to_string(line_facets + 1) + " has more than 3 vertices");
      tri[nv++] = Vec3(a, b, c);
    } else if (word == "endfacet") {
      if (nv != 3) fail(path, "facet " + std::to_string(line_facets + 1) + " has " + std::to_string(nv) + " vertices");
      mesh.triangles.push_back(tri);
      ++line_facets;
      nv = 0;
    }
  }
  if (mesh.triangles.empty()) fail(path, "no facets found (not an ASCII or binary STL file?)");
  return mesh;
}

}  // namespace

TriangleMesh read_stl(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path, "cannot be opened");
  std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (data.size() < 15) fail(path, "file too short to be STL (" + std::to_string(data.size()) + " bytes)");
  TriangleMesh mesh;
  bool binary = false;
  if (data.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    binary = (84 + static_cast<std::size_t>(count) * 50 == data.size());
  }
  if (binary) {
    mesh = parse_binary(path, data);
  } else if (data.compare(0, 5, "solid") == 0) {
    mesh = parse_ascii(path, data);
  } else if (data.size() >= 84) {
    mesh = parse_binary(path, data);  // reports truncation
  } else {
    fail(path, "neither ASCII ('solid ...') nor binary STL");
  }
  if (mesh.triangles.empty()) fail(path, "contains no facets");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (const Vec3& v : tri)
      if (!v.allFinite()) fail(path, "facet " + std::to_string(t + 1) + " has a non-finite coordinate");
    if ((tri[1] - tri[0]).cross(tri[2] - tri[0]).norm() <= 0.0)
      fail(path, "facet " + std::to_string(t + 1) + " is degenerate (zero area)");
  }
  return mesh;
}

double TriangleMesh::area() const {
  double a = 0.0;
  for (const auto& t : triangles) a += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
  return a;
}

double TriangleMesh::signed_volume() const {
  double v = 0.0;
  for (const auto& t : triangles) v += t[0].dot(t[1].cross(t[2])) / 6.0;
  return v;
}

bool TriangleMesh::is_closed() const {
  if (triangles.empty()) return false;
  Vec3 lo = triangles[0][0], hi = lo;
  for (const auto& t : triangles)
    for (const Vec3& v : t) { lo = lo.cwiseMin(v); hi = hi.cwiseMax(v); }
  const double tol = 1e-9 * std::max(1e-300, (hi - lo).norm());
  auto key = [&](const Vec3& v) {
    return std::make_tuple(std::llround(v.x() / tol), std::llround(v.y() / tol), std::llround(v.z() / tol));
  };
  using Key = std::tuple<long long, long long, long long>;
  std::map<std::pair<Key, Key>, int> edges;  // directed edge count
  for (const auto& t : triangles)
    for (int e = 0; e < 3; ++e) ++edges[{key(t[e]), key(t[(e + 1) % 3])}];
  for (const auto& [edge, count] : edges) {
    if (count != 1) return false;
    auto back = edges.find({edge.second, edge.first});
    if (back == edges.end() || back->second != 1) return false;
  }
  return true;
}

}  // namespace sph_ale
