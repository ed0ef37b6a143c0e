// MoveIt SRDF reader (srdf.h). tinyxml2 stays in this file.
#include "rsc/model/srdf.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include <tinyxml2.h>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

class SrdfReader {
 public:
  explicit SrdfReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& reason, int line = -1,
                         const std::string& element = {}) const {
    throw InputError(file_, reason, line, element);
  }

  std::string required(const XMLElement& e, const char* attribute,
                       const std::string& element) const {
    const char* v = e.Attribute(attribute);
    if (!v || !*v) {
      fail(std::string("<") + e.Name() + "> needs a non-empty '" + attribute + "' attribute",
           e.GetLineNum(), element);
    }
    return v;
  }

  SrdfGroup group(const XMLElement& e) const {
    SrdfGroup g;
    g.name = required(e, "name", "group");
    g.line = e.GetLineNum();
    const std::string element = "group '" + g.name + "'";
    for (const XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      if (tag == "link") {
        g.links.push_back(required(*c, "name", element));
      } else if (tag == "joint") {
        g.joints.push_back(required(*c, "name", element));
      } else if (tag == "chain") {
        g.chains.emplace_back(required(*c, "base_link", element), required(*c, "tip_link", element));
      } else if (tag == "group") {
        g.subgroups.push_back(required(*c, "name", element));
      }
    }
    return g;
  }

  SrdfGroupState groupState(const XMLElement& e) const {
    SrdfGroupState s;
    s.name = required(e, "name", "group_state");
    s.line = e.GetLineNum();
    const std::string element = "group_state '" + s.name + "'";
    s.group = required(e, "group", element);
    for (const XMLElement* c = e.FirstChildElement("joint"); c;
         c = c->NextSiblingElement("joint")) {
      const std::string joint = required(*c, "name", element);
      const std::string text = required(*c, "value", element + " joint '" + joint + "'");
      // One number: multi-DOF joints (several values) are not supported.
      const char* begin = text.c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
      if (end == begin || (end && *end) || errno == ERANGE || !std::isfinite(v)) {
        fail("joint '" + joint + "' value '" + text + "' is not one finite number",
             c->GetLineNum(), element);
      }
      for (const auto& [name, value] : s.joint_values) {
        if (name == joint) fail("joint '" + joint + "' is given twice", c->GetLineNum(), element);
      }
      s.joint_values.emplace_back(joint, v);
    }
    return s;
  }

  SrdfDisabledPair disabledPair(const XMLElement& e) const {
    SrdfDisabledPair p;
    p.line = e.GetLineNum();
    p.link1 = required(e, "link1", "disable_collisions");
    p.link2 = required(e, "link2", "disable_collisions");
    if (const char* r = e.Attribute("reason")) p.reason = r;
    return p;
  }

 private:
  std::string file_;
};

}  // namespace

const SrdfGroupState* SrdfModel::groupState(const std::string& name) const {
  for (const SrdfGroupState& s : group_states) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string SrdfModel::groupStateNames() const {
  std::string out;
  for (const SrdfGroupState& s : group_states) out += (out.empty() ? "" : ", ") + s.name;
  return out.empty() ? std::string("none") : out;
}

SrdfModel readSrdf(const fs::path& path) {
  SrdfModel srdf;
  std::error_code ec;
  srdf.file = fs::absolute(path, ec).lexically_normal();
  if (ec) srdf.file = path;
  const SrdfReader reader(srdf.file.string());
  std::string xml;
  try {
    xml = readInputFile(srdf.file, "SRDF file");
  } catch (const InputError& e) {
    reader.fail(e.reason());
  }

  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const char* detail = doc.ErrorStr();
    reader.fail(std::string("malformed XML: ") + (detail ? detail : doc.ErrorName()),
                doc.ErrorLineNum() > 0 ? doc.ErrorLineNum() : -1);
  }
  const XMLElement* robot = doc.RootElement();
  if (!robot || std::strcmp(robot->Name(), "robot") != 0) {
    reader.fail("the root element must be <robot>", robot ? robot->GetLineNum() : -1);
  }
  if (const char* name = robot->Attribute("name")) srdf.robot_name = name;
  for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "group") {
      srdf.groups.push_back(reader.group(*e));
    } else if (tag == "group_state") {
      srdf.group_states.push_back(reader.groupState(*e));
    } else if (tag == "disable_collisions") {
      srdf.disable_collisions.push_back(reader.disabledPair(*e));
    }
  }
  return srdf;
}

void checkSrdfAgainstRobot(const SrdfModel& srdf, const RobotModel& robot) {
  const std::string file = srdf.file.string();
  const std::string urdf = robot.sourceFile().string();
  for (const SrdfDisabledPair& p : srdf.disable_collisions) {
    for (const std::string* link : {&p.link1, &p.link2}) {
      if (robot.linkIndex(*link) < 0) {
        throw InputError(file, "link '" + *link + "' is not in the URDF " + urdf, p.line,
                         "disable_collisions");
      }
    }
  }
  std::set<std::string> groups;
  for (const SrdfGroup& g : srdf.groups) groups.insert(g.name);
  for (const SrdfGroupState& s : srdf.group_states) {
    const std::string element = "group_state '" + s.name + "'";
    if (!groups.count(s.group)) {
      throw InputError(file, "group '" + s.group + "' is not defined in this SRDF", s.line,
                       element);
    }
    for (const auto& [joint, value] : s.joint_values) {
      if (robot.jointIndex(joint) < 0) {
        throw InputError(file, "joint '" + joint + "' is not in the URDF " + urdf, s.line,
                         element);
      }
    }
  }
}

}  // namespace rsc
