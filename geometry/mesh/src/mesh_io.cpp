// loadMesh: every format assimp reads, merged into one TriangleMesh in metres.
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/common/numeric_policy.h"
#include "rsc/mesh/mesh.h"

namespace rsc {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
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

// Splits text into whitespace-separated tokens, each with its 1-based line.
struct Token {
  std::string_view text;
  int line;
};
std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else {
      const std::size_t start = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      tokens.push_back({text.substr(start, i - start), line});
    }
  }
  return tokens;
}

// A number the whole token spells (nan and inf included: validateMesh
// reports those with a clearer message later).
bool isNumber(std::string_view token, double* value = nullptr) {
  if (token.empty() || token.size() > 64) return false;
  const std::string s(token);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  if (value != nullptr) *value = v;
  return true;
}

bool equalsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

// assimp 5.2's ASCII STL reader throws, and leaks, on a bad number; check the
// syntax it relies on first, and report the line.
void checkAsciiStl(const std::string& file, const std::string& bytes) {
  // Streamed: a large ASCII STL has tens of millions of tokens.
  const std::string_view text(bytes);
  std::size_t pos = 0;
  int line = 1;
  auto next = [&](Token* t) {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) {
      if (text[pos] == '\n') ++line;
      ++pos;
    }
    if (pos >= text.size()) return false;
    const std::size_t start = pos;
    while (pos < text.size() && !std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    *t = {text.substr(start, pos - start), line};
    return true;
  };
  int in_facet = -1;  // vertices seen in the open facet, or -1 outside one
  Token t;
  while (next(&t)) {
    if (equalsNoCase(t.text, "solid") || equalsNoCase(t.text, "endsolid")) {
      // The name runs to the end of its line.
      while (pos < text.size() && text[pos] != '\n') ++pos;
    } else if (equalsNoCase(t.text, "facet")) {
      if (in_facet >= 0) throw InputError(file, "ASCII STL: 'facet' inside a facet", t.line);
      in_facet = 0;
    } else if (equalsNoCase(t.text, "normal") || equalsNoCase(t.text, "vertex")) {
      Token number;
      for (int k = 0; k < 3; ++k) {
        const bool have = next(&number);
        if (!have || !isNumber(number.text)) {
          throw InputError(file,
                           "ASCII STL: expected three numbers after '" + std::string(t.text) + "'",
                           have ? number.line : t.line);
        }
      }
      if (equalsNoCase(t.text, "vertex")) {
        if (in_facet < 0) throw InputError(file, "ASCII STL: 'vertex' outside a facet", t.line);
        ++in_facet;
      }
    } else if (equalsNoCase(t.text, "endfacet")) {
      if (in_facet != 3) {
        throw InputError(file,
                         "ASCII STL: facet with " + std::to_string(std::max(in_facet, 0)) +
                             " vertices (expected 3)",
                         t.line);
      }
      in_facet = -1;
    }
  }
  if (in_facet >= 0) throw InputError(file, "ASCII STL: file ends inside a facet");
}

// assimp decides binary first (size == 84 + 50 * count), then ASCII ("solid"
// and plain text). A binary STL with missing triangles is reported here:
// assimp would only say it cannot tell the storage format.
void checkStl(const std::string& file, const std::string& bytes) {
  std::uint32_t count = 0;
  if (bytes.size() >= 84) {
    for (int i = 0; i < 4; ++i) {
      count |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[80 + i])) << (8 * i);
    }
    if (bytes.size() == 84 + 50ULL * count) return;
  }
  if (looksLikeAsciiStl(bytes)) {
    checkAsciiStl(file, bytes);
    return;
  }
  if (bytes.size() < 84) {
    throw InputError(file, "truncated binary STL: " + std::to_string(bytes.size()) +
                               " bytes, shorter than the 84-byte header");
  }
  const std::uint64_t needed = 84 + 50ULL * count;
  if (bytes.size() < needed) {
    throw InputError(file, "truncated binary STL: header declares " + std::to_string(count) +
                               " triangles (" + std::to_string(needed) + " bytes), file has " +
                               std::to_string(bytes.size()) + " bytes");
  }
  throw InputError(file, "binary STL: header declares " + std::to_string(count) + " triangles (" +
                             std::to_string(needed) + " bytes), file has " +
                             std::to_string(bytes.size() - needed) + " bytes more");
}

// --- PLY -------------------------------------------------------------------
// assimp 5.2's PLY reader loops forever on a header without end_header,
// aborts on a face without indices and silently drops data it cannot place.
// The structure is checked here; assimp still does the reading.

int plyTypeSize(std::string_view type) {
  static const std::pair<const char*, int> kTypes[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},   {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},    {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8},
  };
  for (const auto& [name, size] : kTypes) {
    if (type == name) return size;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  std::string type;        // item type
  std::string count_type;  // list count type; empty for a scalar
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads an unsigned list count of `type` at `p`.
bool readPlyCount(const unsigned char* p, std::string_view type, bool big_endian,
                  std::uint64_t* out) {
  const int size = plyTypeSize(type);
  std::uint64_t u = 0;
  for (int i = 0; i < size; ++i) {
    const int b = big_endian ? i : size - 1 - i;
    u = (u << 8) | p[b];
  }
  const bool is_signed = type == "char" || type == "int8" || type == "short" || type == "int16" ||
                         type == "int" || type == "int32";
  if (type == "float" || type == "float32" || type == "double" || type == "float64") {
    return false;  // a list count must be an integer
  }
  if (is_signed && (u >> (8 * size - 1)) != 0) return false;  // negative
  *out = u;
  return true;
}

void checkPly(const std::string& file, const std::string& bytes) {
  // Header lines.
  std::size_t pos = 0;
  int line_no = 0;
  auto nextLine = [&](std::string* line) {
    if (pos >= bytes.size()) return false;
    std::size_t nl = bytes.find('\n', pos);
    if (nl == std::string::npos) nl = bytes.size();
    *line = bytes.substr(pos, nl - pos);
    if (!line->empty() && line->back() == '\r') line->pop_back();
    pos = nl + 1;
    ++line_no;
    return true;
  };
  std::string line;
  if (!nextLine(&line) || line != "ply") throw InputError(file, "PLY: missing 'ply' magic", 1);
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (nextLine(&line)) {
    const std::vector<Token> tok = tokenize(line);
    if (tok.empty()) continue;
    const std::string_view key = tok[0].text;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      if (tok.size() < 2) throw InputError(file, "PLY: bad format line", line_no);
      format = std::string(tok[1].text);
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        throw InputError(file, "PLY: unknown format '" + format + "'", line_no);
      }
    } else if (key == "element") {
      double count = -1;
      if (tok.size() != 3 || !isNumber(tok[2].text, &count) || count < 0 ||
          count != std::floor(count) || count > 4e9) {
        throw InputError(file, "PLY: bad element line", line_no);
      }
      elements.push_back({std::string(tok[1].text), static_cast<std::uint64_t>(count), {}});
    } else if (key == "property") {
      if (elements.empty()) throw InputError(file, "PLY: property before any element", line_no);
      PlyProperty prop;
      if (tok.size() == 5 && tok[1].text == "list") {
        prop.count_type = std::string(tok[2].text);
        prop.type = std::string(tok[3].text);
        prop.name = std::string(tok[4].text);
        if (plyTypeSize(prop.count_type) == 0) {
          throw InputError(file, "PLY: unknown type '" + prop.count_type + "'", line_no);
        }
      } else if (tok.size() == 3) {
        prop.type = std::string(tok[1].text);
        prop.name = std::string(tok[2].text);
      } else {
        throw InputError(file, "PLY: bad property line", line_no);
      }
      if (plyTypeSize(prop.type) == 0) {
        throw InputError(file, "PLY: unknown type '" + prop.type + "'", line_no);
      }
      elements.back().properties.push_back(prop);
    } else {
      throw InputError(file, "PLY: unexpected header line '" + line + "'", line_no);
    }
  }
  if (!ended) throw InputError(file, "PLY: header has no end_header line");
  if (format.empty()) throw InputError(file, "PLY: header has no format line");

  // Body: every declared entry must be there, and faces need indices.
  if (format == "ascii") {
    for (const PlyElement& el : elements) {
      const bool is_face = el.name == "face";
      for (std::uint64_t e = 0; e < el.count; ++e) {
        // Each entry on its own line, as assimp reads it.
        do {
          if (!nextLine(&line)) {
            throw InputError(file, "PLY: file ends after " + std::to_string(e) + " of " +
                                       std::to_string(el.count) + " '" + el.name + "' entries");
          }
        } while (line.find_first_not_of(" \t") == std::string::npos);
        const std::vector<Token> tok = tokenize(line);
        std::size_t k = 0;
        for (const PlyProperty& prop : el.properties) {
          std::uint64_t n = 1;
          if (!prop.count_type.empty()) {
            double c = -1;
            if (k >= tok.size() || !isNumber(tok[k].text, &c) || c < 0 || c != std::floor(c) ||
                c > 1e9) {
              throw InputError(file, "PLY: bad list count", line_no,
                               el.name + " " + std::to_string(e));
            }
            n = static_cast<std::uint64_t>(c);
            ++k;
            if (is_face && n == 0) {
              throw InputError(file, "PLY: face without vertices", line_no,
                               "face " + std::to_string(e));
            }
          }
          for (std::uint64_t j = 0; j < n; ++j, ++k) {
            if (k >= tok.size() || !isNumber(tok[k].text)) {
              throw InputError(file, "PLY: expected a number for property '" + prop.name + "'",
                               line_no, el.name + " " + std::to_string(e));
            }
          }
        }
        if (k != tok.size()) {
          throw InputError(
              file, "PLY: " + std::to_string(tok.size()) + " values, expected " + std::to_string(k),
              line_no, el.name + " " + std::to_string(e));
        }
      }
    }
    return;
  }
  const bool big_endian = format == "binary_big_endian";
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  std::uint64_t at = std::min<std::uint64_t>(pos, bytes.size());
  const std::uint64_t size = bytes.size();
  for (const PlyElement& el : elements) {
    const bool is_face = el.name == "face";
    bool fixed = true;
    std::uint64_t entry_size = 0;
    for (const PlyProperty& prop : el.properties) {
      fixed = fixed && prop.count_type.empty();
      entry_size += static_cast<std::uint64_t>(plyTypeSize(prop.type));
    }
    auto truncated = [&](std::uint64_t e) {
      return InputError(file, "PLY: file ends after " + std::to_string(e) + " of " +
                                  std::to_string(el.count) + " '" + el.name + "' entries");
    };
    if (fixed) {
      if (entry_size * el.count > size - at) {
        throw truncated(entry_size == 0 ? 0 : (size - at) / entry_size);
      }
      at += entry_size * el.count;
      continue;
    }
    for (std::uint64_t e = 0; e < el.count; ++e) {
      for (const PlyProperty& prop : el.properties) {
        const auto item = static_cast<std::uint64_t>(plyTypeSize(prop.type));
        if (prop.count_type.empty()) {
          if (item > size - at) throw truncated(e);
          at += item;
          continue;
        }
        const auto csize = static_cast<std::uint64_t>(plyTypeSize(prop.count_type));
        if (csize > size - at) throw truncated(e);
        std::uint64_t n = 0;
        if (!readPlyCount(data + at, prop.count_type, big_endian, &n)) {
          throw InputError(file, "PLY: bad list count", -1, el.name + " " + std::to_string(e));
        }
        at += csize;
        if (is_face && n == 0) {
          throw InputError(file, "PLY: face without vertices", -1, "face " + std::to_string(e));
        }
        if (n > (size - at) / item) throw truncated(e);
        at += n * item;
      }
    }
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

// assimp silently falls back to metres for an unreadable <unit meter>; a
// mesh 100 times too large is worse than an error.
void checkColladaUnit(const std::string& file, const std::string& xml) {
  std::size_t pos = 0;
  while ((pos = xml.find("<unit", pos)) != std::string::npos) {
    const std::size_t after = pos + 5;
    pos = after;
    if (after >= xml.size() || !(std::isspace(static_cast<unsigned char>(xml[after])) ||
                                 xml[after] == '/' || xml[after] == '>')) {
      continue;
    }
    const std::size_t gt = xml.find('>', after);
    const std::string tag = xml.substr(after, gt == std::string::npos ? gt : gt - after);
    std::size_t m = tag.find("meter");
    while (m != std::string::npos && m > 0 &&
           !std::isspace(static_cast<unsigned char>(tag[m - 1]))) {
      m = tag.find("meter", m + 1);
    }
    if (m == std::string::npos) continue;
    std::size_t q = tag.find_first_of("\"'", m);
    if (q == std::string::npos) continue;
    const std::size_t q2 = tag.find(tag[q], q + 1);
    if (q2 == std::string::npos) continue;
    std::string value = tag.substr(q + 1, q2 - q - 1);
    value.erase(0, value.find_first_not_of(" \t\r\n"));
    value.erase(value.find_last_not_of(" \t\r\n") + 1);
    double meter = 0;
    if (!isNumber(value, &meter) || !std::isfinite(meter) || !(meter > 0.0)) {
      throw InputError(file, "COLLADA <unit meter=\"" + value + "\"> is not a positive number");
    }
  }
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

std::atomic<std::uint64_t> mesh_files_parsed{0};

}  // namespace

std::uint64_t meshFilesParsed() { return mesh_files_parsed.load(); }

TriangleMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options,
                      MeshCleanReport* report) {
  mesh_files_parsed.fetch_add(1);
  const std::string file = path.string();
  // Never blocks: a FIFO or a device is refused before assimp opens it.
  std::string bytes = readInputFile(path, "mesh file");
  if (bytes.empty()) throw InputError(file, "mesh file is empty");

  const std::string ext = lowerExtension(path);
  if (ext == "stl") checkStl(file, bytes);
  if (ext == "ply") checkPly(file, bytes);

  Assimp::Importer importer;
  // ROS tools use COLLADA coordinates as they are (Z up); only <unit> applies.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Without meshes assimp would draw the node skeleton as a stand-in mesh.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  const aiScene* scene = nullptr;
  // Post-processing runs separately: on a file without faces it fails with a
  // confusing message ("invalid primitive type: empty") instead of ours.
  if (ext == "dae") {
    checkColladaUnit(file, bytes);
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
  // The importer's output is validated first (bad indices, counts): some
  // importers hand over broken data that would crash the later steps.
  scene = importer.ApplyPostProcessing(aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                       aiProcess_SortByPType);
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
        if (am == nullptr || am->mVertices == nullptr ||
            !(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
          continue;
        }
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
            throw InputError(file, "vertex index out of range in mesh " + std::to_string(index), -1,
                             "face " + std::to_string(f));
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

  // Non-physical magnitudes (a vertex at 1e20 m) break Embree and FCL.
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const std::string element = "vertex " + std::to_string(i) +
                                (s != Eigen::Vector3d::Ones() ? " (scaled)" : std::string());
    for (int k = 0; k < 3; ++k) {
      try {
        checkRange(mesh.vertices[i][k], kCoordinateRange, {file, element});
      } catch (const InputError& e) {
        // Within a thousand times the bound: most likely a CAD export in millimetres.
        if (!(std::fabs(mesh.vertices[i][k]) <= 1000.0 * kCoordinateRange.hi)) throw;
        throw InputError(e.file(),
                         e.reason() + "; a mesh in millimetres? (scale: [0.001, 0.001, 0.001])",
                         e.line(), e.element());
      }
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
