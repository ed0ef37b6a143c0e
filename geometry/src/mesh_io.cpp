// loadMesh: every format assimp reads, merged into one TriangleMesh in metres.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "rsc/geometry/error.h"
#include "rsc/geometry/mesh.h"

namespace rsc {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool readWholeFile(const std::filesystem::path& path, std::string& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

// Same test as assimp's STL reader: "solid" first, and the start is plain text.
bool looksLikeAsciiStl(const std::string& bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  if (bytes.compare(i, 5, "solid") != 0) return false;
  const std::size_t n = std::min<std::size_t>(bytes.size(), 500);
  for (std::size_t k = 0; k < n; ++k) {
    if (static_cast<unsigned char>(bytes[k]) > 127) return false;
  }
  return true;
}

// assimp may accept a binary STL whose triangles are cut off; check the
// header's count against the size ourselves.
void checkBinaryStl(const std::string& file, const std::string& bytes) {
  if (looksLikeAsciiStl(bytes)) return;
  if (bytes.size() < 84) {
    throw InputError(file, "truncated binary STL: " + std::to_string(bytes.size()) +
                               " bytes, shorter than the 84-byte header");
  }
  std::uint32_t count = 0;
  for (int i = 0; i < 4; ++i) {
    count |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[80 + i])) << (8 * i);
  }
  const std::uint64_t needed = 84 + 50ULL * count;
  if (bytes.size() < needed) {
    throw InputError(file, "truncated binary STL: header declares " + std::to_string(count) +
                               " triangles (" + std::to_string(needed) + " bytes), file has " +
                               std::to_string(bytes.size()) + " bytes");
  }
}

// Removes every element named `tag` (with its content, or self-closing).
void stripElements(std::string& xml, const std::string& tag) {
  const std::string open = "<" + tag;
  const std::string close = "</" + tag + ">";
  std::size_t pos = 0;
  while ((pos = xml.find(open, pos)) != std::string::npos) {
    const std::size_t after = pos + open.size();
    // Only this exact tag name: "<image" must not match "<image_foo".
    if (after < xml.size() && !(std::isspace(static_cast<unsigned char>(xml[after])) ||
                                xml[after] == '>' || xml[after] == '/')) {
      pos = after;
      continue;
    }
    const std::size_t gt = xml.find('>', after);
    if (gt == std::string::npos) {
      xml.erase(pos);
      return;
    }
    std::size_t end;
    if (xml[gt - 1] == '/') {
      end = gt + 1;
    } else {
      const std::size_t c = xml.find(close, gt);
      end = c == std::string::npos ? xml.size() : c + close.size();
    }
    xml.erase(pos, end - pos);
  }
}

// assimp 5.2 throws (and leaks) on a COLLADA image without a usable source
// ("Invalid texture, no data or file reference given"). Geometry never needs
// images, so they are removed before parsing; textures then resolve to
// nothing, which assimp only warns about.
std::string stripColladaImages(std::string xml) {
  stripElements(xml, "library_images");
  stripElements(xml, "image");
  return xml;
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

}  // namespace

TriangleMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options,
                      MeshCleanReport* report) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(file, "mesh file does not exist");
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(file, "mesh path is not a regular file");
  }
  std::string bytes;
  if (!readWholeFile(path, bytes)) throw InputError(file, "cannot read mesh file");
  if (bytes.empty()) throw InputError(file, "mesh file is empty");

  const std::string ext = lowerExtension(path);
  if (ext == "stl") checkBinaryStl(file, bytes);

  Assimp::Importer importer;
  // ROS tools use COLLADA coordinates as they are (Z up); only <unit> applies.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = nullptr;
  // Post-processing runs separately: on a file without faces it fails with a
  // confusing message ("invalid primitive type: empty") instead of ours.
  if (ext == "dae") {
    const std::string xml = stripColladaImages(std::move(bytes));
    scene = importer.ReadFileFromMemory(xml.data(), xml.size(), 0, "dae");
  } else {
    // From the path, so that side files (glTF buffers, OBJ materials) resolve.
    scene = importer.ReadFile(file, 0);
  }
  if (scene == nullptr) {
    throw InputError(file, std::string("cannot load mesh: ") + importer.GetErrorString());
  }
  std::size_t num_faces = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    if (scene->mMeshes[i] != nullptr) num_faces += scene->mMeshes[i]->mNumFaces;
  }
  if (num_faces == 0) throw InputError(file, "mesh has no triangles");
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(file, std::string("cannot load mesh: ") + importer.GetErrorString());
  }

  // Merge every mesh of every node, with the node's accumulated transform.
  TriangleMesh mesh;
  if (scene->mRootNode != nullptr) {
    std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack;
    stack.emplace_back(scene->mRootNode, toEigen(scene->mRootNode->mTransformation));
    while (!stack.empty()) {
      auto [node, T] = stack.back();
      stack.pop_back();
      const Eigen::Matrix3d L = T.topLeftCorner<3, 3>();
      const Eigen::Vector3d t = T.topRightCorner<3, 1>();
      const bool mirror = L.determinant() < 0.0;
      for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
        const unsigned index = node->mMeshes[mi];
        if (index >= scene->mNumMeshes) continue;
        const aiMesh* am = scene->mMeshes[index];
        if (am == nullptr || !(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        const int offset = static_cast<int>(mesh.vertices.size());
        for (unsigned v = 0; v < am->mNumVertices; ++v) {
          const aiVector3D& p = am->mVertices[v];
          mesh.vertices.push_back(L * Eigen::Vector3d(p.x, p.y, p.z) + t);
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f) {
          const aiFace& face = am->mFaces[f];
          // Points and lines carry no surface.
          if (face.mNumIndices != 3) continue;
          std::array<int, 3> tri;
          for (int k = 0; k < 3; ++k) {
            const unsigned idx = face.mIndices[k];
            tri[k] = idx < am->mNumVertices ? offset + static_cast<int>(idx) : -1;
          }
          if (tri[0] < 0 || tri[1] < 0 || tri[2] < 0) {
            throw InputError(file,
                             "vertex index out of range in mesh " + std::to_string(index),
                             -1, "face " + std::to_string(f));
          }
          if (mirror) std::swap(tri[1], tri[2]);
          mesh.triangles.push_back(tri);
        }
      }
      for (unsigned c = 0; c < node->mNumChildren; ++c) {
        const aiNode* child = node->mChildren[c];
        if (child != nullptr) stack.emplace_back(child, T * toEigen(child->mTransformation));
      }
    }
  }

  // Raw data first, so the error names what the file holds.
  validateMesh(mesh, file);

  const Eigen::Vector3d& s = options.scale;
  if (s != Eigen::Vector3d::Ones()) {
    for (auto& v : mesh.vertices) v = v.cwiseProduct(s);
    if (s.x() * s.y() * s.z() < 0.0) {
      for (auto& tri : mesh.triangles) std::swap(tri[1], tri[2]);
    }
  }

  MeshCleanReport local;
  if (options.clean) local = cleanMesh(mesh, options.clean_options);
  if (report != nullptr) *report = local;
  if (mesh.triangles.empty()) {
    throw InputError(file, "mesh has no triangles (all faces degenerate after cleaning)");
  }
  validateMesh(mesh, file);
  return mesh;
}

}  // namespace rsc
