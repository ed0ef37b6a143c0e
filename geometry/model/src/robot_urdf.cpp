// RobotModel::loadUrdf: urdfdom parsing (its console_bridge output captured
// into the InputError), ROS-style package:// resolution, collision geometry.
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/common/numeric_policy.h"
#include "rsc/model/robot.h"

namespace fs = std::filesystem;

namespace rsc {
namespace {

// --- console_bridge capture --------------------------------------------------

// urdfdom reports why a parse failed only through console_bridge. While one
// of these is alive, everything urdfdom logs lands in `errors` (and nothing on
// stderr). console_bridge's handler is process-global, hence the mutex.
class ConsoleCapture : public console_bridge::OutputHandler {
 public:
  ConsoleCapture() : lock_(mutex()) {
    previous_level_ = console_bridge::getLogLevel();
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
    console_bridge::useOutputHandler(this);
  }
  ~ConsoleCapture() override {
    console_bridge::restorePreviousOutputHandler();
    console_bridge::setLogLevel(previous_level_);
  }
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }

  std::vector<std::string> errors;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  console_bridge::LogLevel previous_level_;
};

std::string joinMessages(const std::vector<std::string>& messages) {
  std::string out;
  for (const std::string& m : messages) {
    if (!out.empty()) out += "; ";
    out += m;
  }
  return out;
}

// --- a light XML scan for line numbers and document order ---------------------

// urdfdom keeps links and joints in std::maps (name order) and drops line
// numbers; this scan recovers both for the direct children of <robot>.
struct ElementInfo {
  int line = -1;
  size_t offset = 0;
};
struct DocumentIndex {
  std::map<std::string, ElementInfo> links, joints;
};

DocumentIndex indexDocument(const std::string& xml) {
  DocumentIndex index;
  int depth = 0;
  int line = 1;
  size_t counted = 0;  // xml[0, counted) has been scanned for newlines
  auto lineAt = [&](size_t pos) {
    for (; counted < pos && counted < xml.size(); ++counted) {
      if (xml[counted] == '\n') ++line;
    }
    return line;
  };
  size_t pos = 0;
  while ((pos = xml.find('<', pos)) != std::string::npos) {
    if (xml.compare(pos, 4, "<!--") == 0) {
      const size_t end = xml.find("-->", pos + 4);
      if (end == std::string::npos) break;
      pos = end + 3;
      continue;
    }
    if (xml.compare(pos, 9, "<![CDATA[") == 0) {
      const size_t end = xml.find("]]>", pos + 9);
      if (end == std::string::npos) break;
      pos = end + 3;
      continue;
    }
    if (xml.compare(pos, 2, "<?") == 0 || xml.compare(pos, 2, "<!") == 0) {
      const size_t end = xml.find('>', pos + 2);
      if (end == std::string::npos) break;
      pos = end + 1;
      continue;
    }
    const bool closing = xml.compare(pos, 2, "</") == 0;
    // Tag end, skipping '>' inside quoted attribute values.
    size_t end = pos + 1;
    char quote = 0;
    for (; end < xml.size(); ++end) {
      const char c = xml[end];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    if (end >= xml.size()) break;
    if (closing) {
      --depth;
      pos = end + 1;
      continue;
    }
    const bool self_closing = xml[end - 1] == '/';
    const std::string tag_text = xml.substr(pos + 1, end - pos - 1);
    const size_t name_end = tag_text.find_first_of(" \t\r\n/");
    const std::string tag = tag_text.substr(0, name_end);
    if (depth == 1 && (tag == "link" || tag == "joint")) {
      // name="..." or name='...'
      size_t a = 0;
      while ((a = tag_text.find("name", a)) != std::string::npos) {
        const bool boundary = a > 0 && std::isspace(static_cast<unsigned char>(tag_text[a - 1]));
        size_t k = a + 4;
        while (k < tag_text.size() && std::isspace(static_cast<unsigned char>(tag_text[k]))) ++k;
        if (boundary && k < tag_text.size() && tag_text[k] == '=') {
          ++k;
          while (k < tag_text.size() && std::isspace(static_cast<unsigned char>(tag_text[k]))) ++k;
          if (k < tag_text.size() && (tag_text[k] == '"' || tag_text[k] == '\'')) {
            const size_t close = tag_text.find(tag_text[k], k + 1);
            if (close != std::string::npos) {
              const std::string name = tag_text.substr(k + 1, close - k - 1);
              auto& map = tag == "link" ? index.links : index.joints;
              map.emplace(name, ElementInfo{lineAt(pos), pos});
            }
          }
          break;
        }
        a += 4;
      }
    }
    if (!self_closing) ++depth;
    pos = end + 1;
  }
  return index;
}

// --- package:// resolution ----------------------------------------------------

constexpr int kPackagePathDepth = 8;
constexpr int kAncestorLevels = 4;  // the URDF's folder and 3 above it
constexpr int kAncestorDepth = 2;
constexpr int kMaxCrawledFolders = 20000;

// <name> of a package.xml, or "" when absent or unreadable.
std::string packageXmlName(const fs::path& package_xml) {
  std::string text;
  try {
    text = readInputFile(package_xml, "package.xml");
  } catch (const InputError&) {
    return {};
  }
  // Strip comments so a commented-out <name> does not count.
  for (size_t c; (c = text.find("<!--")) != std::string::npos;) {
    const size_t e = text.find("-->", c + 4);
    text.erase(c, e == std::string::npos ? std::string::npos : e + 3 - c);
  }
  const size_t open = text.find("<name>");
  if (open == std::string::npos) return {};
  const size_t close = text.find("</name>", open);
  if (close == std::string::npos) return {};
  std::string name = text.substr(open + 6, close - open - 6);
  const char* ws = " \t\r\n";
  const size_t b = name.find_first_not_of(ws);
  if (b == std::string::npos) return {};
  return name.substr(b, name.find_last_not_of(ws) - b + 1);
}

class PackageResolver {
 public:
  PackageResolver(const fs::path& urdf_dir, const std::vector<fs::path>& extra) {
    for (const fs::path& p : extra) {
      if (!p.empty()) roots_.push_back({p, kPackagePathDepth, std::nullopt});
    }
    if (const char* env = std::getenv("RSC_PACKAGE_PATH")) {
      std::stringstream ss(env);
      for (std::string item; std::getline(ss, item, ':');) {
        if (!item.empty()) roots_.push_back({item, kPackagePathDepth, std::nullopt});
      }
    }
    fs::path dir = urdf_dir;
    for (int level = 0; level < kAncestorLevels; ++level) {
      // Never crawl the filesystem root.
      if (dir.empty() || dir == dir.root_path() || dir.parent_path() == dir) break;
      roots_.push_back({dir, kAncestorDepth, std::nullopt});
      dir = dir.parent_path();
    }
  }

  std::optional<fs::path> find(const std::string& name) {
    const auto cached = cache_.find(name);
    if (cached != cache_.end()) return cached->second;
    std::optional<fs::path> found;
    // A package.xml match anywhere beats a folder-name match anywhere.
    for (int pass = 0; pass < 2 && !found; ++pass) {
      for (Root& root : roots_) {
        const std::vector<Folder>& folders = crawl(root);
        for (const Folder& f : folders) {
          if ((pass == 0 ? f.xml_name : f.folder_name) == name) {
            found = f.path;
            break;
          }
        }
        if (found) break;
      }
    }
    cache_.emplace(name, found);
    return found;
  }

  std::string describeRoots() const {
    std::string out;
    for (const Root& r : roots_) {
      if (!out.empty()) out += ", ";
      out += r.dir.string();
    }
    return out.empty() ? std::string("(none)") : out;
  }

 private:
  struct Folder {
    fs::path path;
    std::string folder_name;
    std::string xml_name;
  };
  struct Root {
    fs::path dir;
    int max_depth;
    std::optional<std::vector<Folder>> folders;  // crawled lazily, once
  };

  // Breadth-first, children sorted, so the shallowest match wins and the
  // result does not depend on directory iteration order.
  const std::vector<Folder>& crawl(Root& root) {
    if (root.folders) return *root.folders;
    root.folders.emplace();
    std::set<fs::path> visited;  // canonical paths, against symlink cycles
    std::deque<std::pair<fs::path, int>> queue{{root.dir, 0}};
    std::error_code ec;
    while (!queue.empty() && static_cast<int>(visited.size()) < kMaxCrawledFolders) {
      auto [dir, depth] = queue.front();
      queue.pop_front();
      if (!fs::is_directory(dir, ec)) continue;
      const fs::path canonical = fs::weakly_canonical(dir, ec);
      if (ec || !visited.insert(canonical).second) continue;
      Folder f;
      f.path = dir;
      f.folder_name = dir.filename().string();
      if (f.folder_name.empty()) f.folder_name = dir.parent_path().filename().string();
      if (fs::is_regular_file(dir / "package.xml", ec))
        f.xml_name = packageXmlName(dir / "package.xml");
      root.folders->push_back(std::move(f));
      if (depth >= root.max_depth) continue;
      std::vector<fs::path> children;
      for (fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
           !ec && it != end; it.increment(ec)) {
        const std::string leaf = it->path().filename().string();
        if (leaf.empty() || leaf[0] == '.') continue;
        std::error_code ec2;
        if (it->is_directory(ec2)) children.push_back(it->path());
      }
      std::sort(children.begin(), children.end());
      for (fs::path& c : children) queue.emplace_back(std::move(c), depth + 1);
    }
    return *root.folders;
  }

  std::vector<Root> roots_;
  std::map<std::string, std::optional<fs::path>> cache_;
};

// %XX decoding for file:// URIs.
std::string percentDecode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// package://, file:// or a plain path (relative to `dir`), normalized; throws
// std::invalid_argument with the reason. Does not check that the file exists.
fs::path resolveUri(PackageResolver& resolver, const std::string& uri, const fs::path& dir) {
  fs::path path;
  const std::string kPackage = "package://";
  const std::string kFile = "file://";
  if (uri.compare(0, kPackage.size(), kPackage) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty() || slash == std::string::npos || slash + 1 >= rest.size()) {
      throw std::invalid_argument("malformed package URI (want package://NAME/PATH)");
    }
    const std::optional<fs::path> package = resolver.find(name);
    if (!package) {
      throw std::invalid_argument(
          "package '" + name +
          "' not found (a folder whose package.xml names it, or a folder of that name, "
          "under: " +
          resolver.describeRoots() + "; add its parent folder to RSC_PACKAGE_PATH)");
    }
    path = *package / rest.substr(slash + 1);
  } else if (uri.compare(0, kFile.size(), kFile) == 0) {
    std::string p = percentDecode(uri.substr(kFile.size()));
    // file://localhost/abs/path
    if (p.compare(0, 10, "localhost/") == 0) p = p.substr(9);
    path = p;
  } else if (uri.find("://") != std::string::npos) {
    throw std::invalid_argument(
        "unsupported URI scheme (use a relative path, file:// or package://)");
  } else {
    path = uri;
  }
  if (path.is_relative()) path = dir / path;
  return path.lexically_normal();
}

// --- the loader -----------------------------------------------------------------

Pose toPose(const urdf::Pose& p) {
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (!(q.norm() > 0.0)) q = Eigen::Quaterniond::Identity();
  return poseFromXyzQuat(Eigen::Vector3d(p.position.x, p.position.y, p.position.z), q.normalized());
}

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

class UrdfLoader {
 public:
  UrdfLoader(const fs::path& urdf_path, const UrdfLoadOptions& options)
      : file_(urdf_path.string()),
        dir_(fs::absolute(urdf_path).parent_path()),
        resolver_(dir_, options.package_path),
        mesh_source_(options.mesh_source) {}

  [[noreturn]] void fail(const std::string& reason, int line = -1,
                         const std::string& element = {}) const {
    throw InputError(file_, reason, line, element);
  }

  std::string readFile(const fs::path& path) const {
    try {
      return readInputFile(path, "URDF file");
    } catch (const InputError& e) {
      fail(e.reason());
    }
  }

  // Origins within 1 km, sizes positive and within 1 km (numeric_policy.h).
  void checkOrigin(const urdf::Pose& p, int line, const std::string& element) const {
    const double xyz[3] = {p.position.x, p.position.y, p.position.z};
    for (int k = 0; k < 3; ++k)
      checkRange(xyz[k], kCoordinateRange, {file_, element + ": <origin xyz>", line});
    const double q[4] = {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w};
    for (double v : q) checkFinite(v, {file_, element + ": <origin rpy>", line});
  }
  void checkSize(double v, const char* what, int line, const std::string& element) const {
    checkRange(v, kLengthRange, {file_, element + ": " + what, line});
  }

  urdf::ModelInterfaceSharedPtr parse(const std::string& xml) {
    // Well-formed XML first: urdfdom's tinyxml says only "Error parsing
    // Element." for a tag left open; tinyxml2 says which and on what line.
    {
      tinyxml2::XMLDocument doc;
      if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
        if (doc.ErrorID() == tinyxml2::XML_ERROR_EMPTY_DOCUMENT)
          fail("the URDF file is empty (no XML element)");
        const char* detail = doc.ErrorStr();
        fail(std::string("malformed XML: ") + (detail ? detail : doc.ErrorName()),
             doc.ErrorLineNum() > 0 ? doc.ErrorLineNum() : -1);
      }
    }
    ConsoleCapture capture;
    urdf::ModelInterfaceSharedPtr model;
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.errors.push_back(e.what());
      model.reset();
    }
    if (!model) {
      std::vector<std::string> errors = capture.errors;
      // urdfdom follows the specific message with generic ones; keep the specific first.
      if (errors.empty()) errors.push_back("urdfdom could not parse the file");
      fail("invalid URDF: " + joinMessages(errors), lineOfMessage(errors.front()),
           elementOfMessage(errors.front()));
    }
    // urdfdom skips a <collision> it cannot parse (an unknown geometry such as
    // <capsule>) and goes on: losing collision geometry silently is unsafe.
    for (const std::string& e : capture.errors) {
      if (e.find("collision") != std::string::npos) {
        fail("invalid URDF: " + joinMessages(capture.errors), lineOfMessage(e),
             elementOfMessage(e));
      }
    }
    return model;
  }

  // urdfdom names elements as "Joint [x]" / "Link [x]" in its messages.
  std::pair<std::string, std::string> namedElement(const std::string& msg) const {
    for (const char* kind : {"Joint [", "joint [", "Link [", "link ["}) {
      const size_t a = msg.find(kind);
      if (a == std::string::npos) continue;
      const size_t b = a + std::strlen(kind);
      const size_t c = msg.find(']', b);
      if (c == std::string::npos) continue;
      const bool is_joint = kind[0] == 'J' || kind[0] == 'j';
      return {is_joint ? "joint" : "link", msg.substr(b, c - b)};
    }
    return {};
  }
  int lineOfMessage(const std::string& msg) const {
    auto [kind, name] = namedElement(msg);
    if (kind.empty()) return -1;
    return kind == "joint" ? jointLine(name) : linkLine(name);
  }
  std::string elementOfMessage(const std::string& msg) const {
    auto [kind, name] = namedElement(msg);
    return kind.empty() ? std::string() : kind + " '" + name + "'";
  }

  int linkLine(const std::string& name) const {
    const auto it = index_.links.find(name);
    return it == index_.links.end() ? -1 : it->second.line;
  }
  int jointLine(const std::string& name) const {
    const auto it = index_.joints.find(name);
    return it == index_.joints.end() ? -1 : it->second.line;
  }
  size_t jointOffset(const std::string& name) const {
    const auto it = index_.joints.find(name);
    return it == index_.joints.end() ? std::string::npos : it->second.offset;
  }

  fs::path resolveMesh(const std::string& uri, const std::string& link) {
    const std::string element = "link '" + link + "'";
    const int line = linkLine(link);
    if (uri.empty()) fail("collision <mesh> has an empty filename", line, element);
    fs::path path;
    try {
      path = resolveUri(resolver_, uri, dir_);
    } catch (const std::invalid_argument& e) {
      fail("collision mesh '" + uri + "': " + e.what(), line, element);
    }
    const std::string problem = regularFileProblem(path);
    if (!problem.empty()) {
      fail("collision mesh '" + uri + "' not found: " + path.string() + " " + problem, line,
           element);
    }
    return path;
  }

  std::shared_ptr<const TriangleMesh> loadMeshShared(const fs::path& path,
                                                     const Eigen::Vector3d& scale,
                                                     const std::string& uri,
                                                     const std::string& link) {
    std::error_code ec;
    fs::path key_path = fs::weakly_canonical(path, ec);
    if (ec) key_path = path;
    auto key = std::make_tuple(key_path.string(), scale.x(), scale.y(), scale.z());
    const auto it = meshes_.find(key);
    if (it != meshes_.end()) return it->second;
    MeshLoadOptions options;
    options.scale = scale;
    std::shared_ptr<const TriangleMesh> mesh;
    try {
      if (mesh_source_) mesh = mesh_source_->find(path, options);
      if (!mesh) mesh = std::make_shared<const TriangleMesh>(loadMesh(path, options));
    } catch (const std::exception& e) {
      fail("cannot load collision mesh '" + uri + "': " + e.what(), linkLine(link),
           "link '" + link + "'");
    }
    meshes_.emplace(key, mesh);
    return mesh;
  }

  Shape convertCollision(const urdf::Collision& c, const std::string& link) {
    const std::string element = "link '" + link + "'";
    const int line = linkLine(link);
    Shape s;
    checkOrigin(c.origin, line, element);
    s.X_LS = toPose(c.origin);
    if (!c.geometry) fail("collision element without geometry", line, element);
    switch (c.geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& g = static_cast<const urdf::Box&>(*c.geometry);
        s.kind = Shape::Kind::Box;
        s.box_size = Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z);
        if (!finitePositive(g.dim.x) || !finitePositive(g.dim.y) || !finitePositive(g.dim.z)) {
          fail("collision <box> size must be positive", line, element);
        }
        for (double d : {g.dim.x, g.dim.y, g.dim.z}) checkSize(d, "<box size>", line, element);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& g = static_cast<const urdf::Cylinder&>(*c.geometry);
        s.kind = Shape::Kind::Cylinder;
        s.radius = g.radius;
        s.length = g.length;
        if (!finitePositive(g.radius) || !finitePositive(g.length)) {
          fail("collision <cylinder> radius and length must be positive", line, element);
        }
        checkSize(g.radius, "<cylinder radius>", line, element);
        checkSize(g.length, "<cylinder length>", line, element);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& g = static_cast<const urdf::Sphere&>(*c.geometry);
        s.kind = Shape::Kind::Sphere;
        s.radius = g.radius;
        if (!finitePositive(g.radius))
          fail("collision <sphere> radius must be positive", line, element);
        checkSize(g.radius, "<sphere radius>", line, element);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& g = static_cast<const urdf::Mesh&>(*c.geometry);
        s.kind = Shape::Kind::Mesh;
        const Eigen::Vector3d scale(g.scale.x, g.scale.y, g.scale.z);
        if (!scale.allFinite() || scale.x() == 0.0 || scale.y() == 0.0 || scale.z() == 0.0) {
          fail("collision mesh '" + g.filename + "': scale must be finite and non-zero", line,
               element);
        }
        for (int k = 0; k < 3; ++k)
          checkRange(scale[k], kScaleRange, {file_, element + ": <mesh scale>", line});
        const fs::path path = resolveMesh(g.filename, link);
        s.mesh_file = path.string();
        s.mesh_scale = scale;
        s.mesh = loadMeshShared(path, scale, g.filename, link);
        break;
      }
      default:
        fail("unsupported collision geometry", line, element);
    }
    return s;
  }

  Joint convertJoint(const urdf::Joint& u) const {
    const std::string element = "joint '" + u.name + "'";
    const int line = jointLine(u.name);
    Joint j;
    j.name = u.name;
    checkOrigin(u.parent_to_joint_origin_transform, line, element);
    j.X_PJ = toPose(u.parent_to_joint_origin_transform);
    switch (u.type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::Prismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = JointType::Fixed;
        break;
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
      default: {
        const std::string type = u.type == urdf::Joint::FLOATING ? "floating"
                                 : u.type == urdf::Joint::PLANAR ? "planar"
                                                                 : "unknown";
        fail("joint type '" + type +
                 "' is not supported (supported: revolute, continuous, prismatic, fixed)",
             line, element);
      }
    }
    if (j.type != JointType::Fixed) {
      const Eigen::Vector3d axis(u.axis.x, u.axis.y, u.axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-9) {
        fail("zero or non-finite <axis>", line, element);
      }
      j.axis = axis.normalized();
    }
    if (u.limits) j.max_velocity = u.limits->velocity;
    if (u.mimic) {
      // Resolved to an index once every joint is loaded (load()).
      if (!std::isfinite(u.mimic->multiplier) || !std::isfinite(u.mimic->offset)) {
        fail("<mimic> multiplier and offset must be finite", line, element);
      }
      j.mimic_multiplier = u.mimic->multiplier;
      j.mimic_offset = u.mimic->offset;
    }
    if (j.type == JointType::Continuous) {
      j.lower = -std::numeric_limits<double>::infinity();
      j.upper = std::numeric_limits<double>::infinity();
    } else if (j.type != JointType::Fixed) {
      // urdfdom already insists on <limit> for revolute and prismatic joints.
      if (!u.limits) fail("no <limit>", line, element);
      j.lower = u.limits->lower;
      j.upper = u.limits->upper;
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || j.lower > j.upper) {
        std::ostringstream msg;
        msg << "invalid <limit>: lower " << j.lower << ", upper " << j.upper;
        fail(msg.str(), line, element);
      }
      const NumericRange& range = j.type == JointType::Prismatic ? kCoordinateRange : kAngleRange;
      checkRange(j.lower, range, {file_, element + ": <limit lower>", line});
      checkRange(j.upper, range, {file_, element + ": <limit upper>", line});
    }
    return j;
  }

  void load(const fs::path& urdf_path, std::string& name, std::vector<Link>& links,
            std::vector<Joint>& joints, std::vector<int>& visual_only) {
    const std::string xml = readFile(urdf_path);
    index_ = indexDocument(xml);
    const urdf::ModelInterfaceSharedPtr model = parse(xml);
    name = model->getName();
    const urdf::LinkConstSharedPtr root = model->getRoot();
    if (!root) fail("URDF has no root link");
    // urdfdom keeps the last of two parent joints of a link without a word
    // and accepts a loop below the root: the walk below would never end.
    std::map<std::string, std::string> parent_joint_of;  // child link -> joint
    std::vector<std::string> joint_names;
    for (const auto& [jname, joint] : model->joints_) joint_names.push_back(jname);
    std::sort(joint_names.begin(), joint_names.end(),
              [&](const std::string& a, const std::string& b) {
                return jointOffset(a) < jointOffset(b);
              });
    for (const std::string& jname : joint_names) {
      const std::string& child = model->joints_.at(jname)->child_link_name;
      const auto [it, inserted] = parent_joint_of.emplace(child, jname);
      if (!inserted) {
        fail("link '" + child + "' has two parent joints, '" + it->second + "' and '" + jname +
                 "' (a URDF must be a tree)",
             jointLine(jname), "joint '" + jname + "'");
      }
    }

    // Depth-first from the root, child joints in document order, so that
    // joint i is the parent joint of link i + 1 (see robot.h).
    struct Item {
      urdf::LinkConstSharedPtr link;
      urdf::JointConstSharedPtr parent_joint;  // null for the root
      int parent_link;
    };
    std::vector<Item> stack{{root, nullptr, -1}};
    while (!stack.empty()) {
      const Item item = stack.back();
      stack.pop_back();
      const urdf::Link& ul = *item.link;
      const int li = static_cast<int>(links.size());
      Link l;
      l.name = ul.name;
      if (item.parent_joint) {
        Joint j = convertJoint(*item.parent_joint);
        j.parent_link = item.parent_link;
        j.child_link = li;
        l.parent_joint = static_cast<int>(joints.size());
        links[item.parent_link].child_joints.push_back(l.parent_joint);
        joints.push_back(std::move(j));
      }
      for (const urdf::CollisionSharedPtr& c : ul.collision_array) {
        if (c) l.collision.push_back(convertCollision(*c, ul.name));
      }
      if (l.collision.empty() && !ul.visual_array.empty()) visual_only.push_back(li);
      links.push_back(std::move(l));

      std::vector<urdf::JointSharedPtr> children = ul.child_joints;
      std::stable_sort(children.begin(), children.end(),
                       [&](const urdf::JointSharedPtr& a, const urdf::JointSharedPtr& b) {
                         return jointOffset(a->name) < jointOffset(b->name);
                       });
      if (links.size() > model->links_.size()) fail("joint cycle below link '" + ul.name + "'");
      // Pushed in reverse so that the first child is expanded first.
      for (auto it = children.rbegin(); it != children.rend(); ++it) {
        const urdf::LinkConstSharedPtr child = model->getLink((*it)->child_link_name);
        if (!child) {
          fail("joint '" + (*it)->name + "' names unknown child link '" + (*it)->child_link_name +
                   "'",
               jointLine((*it)->name), "joint '" + (*it)->name + "'");
        }
        stack.push_back({child, *it, li});
      }
    }
    // Links the walk did not reach hang below a loop of joints (with one
    // parent each, they have no root of their own).
    if (links.size() < model->links_.size()) {
      std::set<std::string> reached;
      for (const Link& l : links) reached.insert(l.name);
      std::string missing;
      for (const auto& [lname, link] : model->links_) {
        if (!reached.count(lname)) missing += (missing.empty() ? "'" : ", '") + lname + "'";
      }
      fail("links " + missing + " are not below the root link '" + root->name +
           "' (a joint cycle)");
    }

    // <mimic joint="MASTER">: the master must exist, and mimics must not loop.
    for (Joint& j : joints) {
      const urdf::JointConstSharedPtr u = model->getJoint(j.name);
      if (!u || !u->mimic) continue;
      const std::string& master = u->mimic->joint_name;
      const std::string element = "joint '" + j.name + "'";
      const auto found = std::find_if(joints.begin(), joints.end(),
                                      [&](const Joint& k) { return k.name == master; });
      if (found == joints.end()) {
        fail("<mimic joint=\"" + master + "\">: no joint named '" + master + "'", jointLine(j.name),
             element);
      }
      if (found->type == JointType::Fixed || j.type == JointType::Fixed) {
        fail("<mimic joint=\"" + master + "\">: a fixed joint can neither mimic nor be mimicked",
             jointLine(j.name), element);
      }
      j.mimic_joint = static_cast<int>(found - joints.begin());
    }
    for (size_t start = 0; start < joints.size(); ++start) {
      size_t steps = 0;
      for (int k = static_cast<int>(start); joints[k].mimic_joint >= 0; k = joints[k].mimic_joint) {
        if (++steps > joints.size()) {
          fail("<mimic> joints form a cycle through '" + joints[start].name + "'",
               jointLine(joints[start].name), "joint '" + joints[start].name + "'");
        }
      }
    }
  }

 private:
  std::string file_;
  fs::path dir_;
  PackageResolver resolver_;
  const MeshSource* mesh_source_ = nullptr;
  DocumentIndex index_;
  std::map<std::tuple<std::string, double, double, double>, std::shared_ptr<const TriangleMesh>>
      meshes_;
};

}  // namespace

fs::path resolveResourceUri(const std::string& uri, const fs::path& base_dir,
                            const UrdfLoadOptions& options) {
  const fs::path dir = fs::absolute(base_dir);
  PackageResolver resolver(dir, options.package_path);
  return resolveUri(resolver, uri, dir);
}

RobotModel RobotModel::loadUrdf(const std::filesystem::path& urdf_path,
                                const UrdfLoadOptions& options) {
  RobotModel robot;
  robot.source_ = fs::absolute(urdf_path).lexically_normal();
  UrdfLoader loader(urdf_path, options);
  loader.load(urdf_path, robot.name_, robot.links_, robot.joints_, robot.visual_only_links_);
  robot.root_ = 0;
  robot.finalizeTopology();
  return robot;
}

}  // namespace rsc
