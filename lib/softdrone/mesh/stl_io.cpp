#include "softdrone/mesh/stl_io.hpp"

#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
static_assert(std::endian::native == std::endian::little, "STL I/O assumes a little-endian host");

void put_float(char* out, double value) {
  const auto f = static_cast<float>(value);
  std::memcpy(out, &f, 4);
}
}  // namespace

void write_stl(const std::filesystem::path& path, const TriMesh& surface,
               const std::string& header) {
  const auto count = static_cast<std::uint32_t>(surface.faces.rows());
  std::vector<char> data(84 + 50 * static_cast<std::size_t>(count), '\0');
  std::memcpy(data.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  std::memcpy(data.data() + 80, &count, 4);
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f) {
    std::array<Eigen::Vector3d, 3> v;
    for (int k = 0; k < 3; ++k) {
      v[static_cast<std::size_t>(k)] = surface.vertices.row(surface.faces(f, k));
    }
    Eigen::Vector3d normal = (v[1] - v[0]).cross(v[2] - v[0]);
    if (normal.norm() > 0.0) normal.normalize();
    char* record = data.data() + 84 + 50 * static_cast<std::size_t>(f);
    for (int k = 0; k < 3; ++k) put_float(record + 4 * k, normal[k]);
    for (std::size_t c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k)
        put_float(record + 12 * (c + 1) + 4 * static_cast<std::size_t>(k), v[c][k]);
    }
  }
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.close();
    if (!out) throw ComputationError("cannot write " + path.string());
  });
}

TriMesh read_stl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 84) throw InputError(path, "", "too short for a binary STL (84-byte header)");
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  if (data.size() != 84 + 50 * static_cast<std::size_t>(count)) {
    throw InputError(path, "",
                     "binary STL declares " + std::to_string(count) + " triangles but has " +
                         std::to_string(data.size()) + " bytes (expected 84 + 50 per triangle)");
  }
  std::map<std::array<float, 3>, int> index;
  std::vector<std::array<float, 3>> vertices;
  TriMesh surface;
  surface.faces.resize(count, 3);
  for (std::uint32_t f = 0; f < count; ++f) {
    const char* record = data.data() + 84 + 50 * static_cast<std::size_t>(f) + 12;
    for (int k = 0; k < 3; ++k) {
      std::array<float, 3> p;
      std::memcpy(p.data(), record + 12 * k, 12);
      auto [it, inserted] = index.emplace(p, static_cast<int>(vertices.size()));
      if (inserted) vertices.push_back(p);
      surface.faces(f, k) = it->second;
    }
  }
  surface.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      surface.vertices(static_cast<Eigen::Index>(v), k) = vertices[v][static_cast<std::size_t>(k)];
    }
  }
  return surface;
}

}  // namespace softdrone
