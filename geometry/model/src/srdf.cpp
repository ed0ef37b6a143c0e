// MoveIt SRDF reader (srdf.h). tinyxml2 stays in this file.
#include "rsc/model/srdf.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <system_error>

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
        g.chains.emplace_back(required(*c, "base_link", element),
                              required(*c, "tip_link", element));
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
        fail("joint '" + joint + "' value '" + text + "' is not one finite number", c->GetLineNum(),
             element);
      }
      for (const auto& [name, value] : s.joint_values) {
        if (name == joint) fail("joint '" + joint + "' is given twice", c->GetLineNum(), element);
      }
      s.joint_values.emplace_back(joint, v);
    }
    return s;
  }

  SrdfVirtualJoint virtualJoint(const XMLElement& e) const {
    SrdfVirtualJoint v;
    v.line = e.GetLineNum();
    v.name = required(e, "name", "virtual_joint");
    const std::string element = "virtual_joint '" + v.name + "'";
    v.type = required(e, "type", element);
    v.parent_frame = required(e, "parent_frame", element);
    v.child_link = required(e, "child_link", element);
    if (v.type != "fixed" && v.type != "planar" && v.type != "floating") {
      fail("type '" + v.type + "' is not one of fixed, planar, floating", v.line, element);
    }
    return v;
  }

  SrdfEndEffector endEffector(const XMLElement& e) const {
    SrdfEndEffector ee;
    ee.line = e.GetLineNum();
    ee.name = required(e, "name", "end_effector");
    const std::string element = "end_effector '" + ee.name + "'";
    ee.parent_link = required(e, "parent_link", element);
    ee.group = required(e, "group", element);
    if (const char* g = e.Attribute("parent_group")) ee.parent_group = g;
    return ee;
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

const SrdfGroup* SrdfModel::group(const std::string& name) const {
  for (const SrdfGroup& g : groups) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

std::string SrdfModel::groupNames() const {
  std::string out;
  for (const SrdfGroup& g : groups) out += (out.empty() ? "" : ", ") + g.name;
  return out.empty() ? std::string("none") : out;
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
    } else if (tag == "virtual_joint") {
      srdf.virtual_joints.push_back(reader.virtualJoint(*e));
    } else if (tag == "end_effector") {
      srdf.end_effectors.push_back(reader.endEffector(*e));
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
  std::set<std::string> virtual_joints;
  for (const SrdfVirtualJoint& v : srdf.virtual_joints) {
    virtual_joints.insert(v.name);
    if (robot.linkIndex(v.child_link) < 0) {
      throw InputError(file, "child_link '" + v.child_link + "' is not in the URDF " + urdf, v.line,
                       "virtual_joint '" + v.name + "'");
    }
  }
  for (const SrdfGroup& g : srdf.groups) {
    const std::string element = "group '" + g.name + "'";
    const auto needLink = [&](const std::string& link) {
      if (robot.linkIndex(link) < 0) {
        throw InputError(file, "link '" + link + "' is not in the URDF " + urdf, g.line, element);
      }
    };
    for (const std::string& l : g.links) needLink(l);
    for (const auto& [base, tip] : g.chains) {
      needLink(base);
      needLink(tip);
    }
    for (const std::string& j : g.joints) {
      if (robot.jointIndex(j) < 0 && !virtual_joints.count(j)) {
        throw InputError(file, "joint '" + j + "' is not in the URDF " + urdf, g.line, element);
      }
    }
    for (const std::string& sub : g.subgroups) {
      if (!groups.count(sub)) {
        throw InputError(file, "subgroup '" + sub + "' is not defined in this SRDF", g.line,
                         element);
      }
    }
  }
  for (const SrdfEndEffector& ee : srdf.end_effectors) {
    const std::string element = "end_effector '" + ee.name + "'";
    if (robot.linkIndex(ee.parent_link) < 0) {
      throw InputError(file, "parent_link '" + ee.parent_link + "' is not in the URDF " + urdf,
                       ee.line, element);
    }
    for (const std::string* g : {&ee.group, &ee.parent_group}) {
      if (!g->empty() && !groups.count(*g)) {
        throw InputError(file, "group '" + *g + "' is not defined in this SRDF", ee.line, element);
      }
    }
  }
  for (const SrdfGroupState& s : srdf.group_states) {
    const std::string element = "group_state '" + s.name + "'";
    if (!groups.count(s.group)) {
      throw InputError(file, "group '" + s.group + "' is not defined in this SRDF", s.line,
                       element);
    }
    for (const auto& [joint, value] : s.joint_values) {
      if (robot.jointIndex(joint) < 0) {
        throw InputError(file, "joint '" + joint + "' is not in the URDF " + urdf, s.line, element);
      }
    }
  }
}

SrdfGroupContents expandSrdfGroup(const SrdfModel& srdf, const RobotModel& robot,
                                  const std::string& group) {
  const std::string file = srdf.file.string();
  std::set<int> joints, links;
  std::set<std::string> virtual_joints;
  std::vector<std::string> stack;  // groups being expanded, for cycles
  std::function<void(const std::string&)> expand = [&](const std::string& name) {
    const SrdfGroup* g = srdf.group(name);
    if (!g) {
      throw InputError(file,
                       "no group '" + name + "' in this SRDF (groups: " + srdf.groupNames() + ")");
    }
    const std::string element = "group '" + name + "'";
    if (std::find(stack.begin(), stack.end(), name) != stack.end()) {
      throw InputError(file, "group '" + name + "' contains itself through its subgroups", g->line,
                       element);
    }
    stack.push_back(name);
    const auto addJoint = [&](int j) {
      if (j < 0) return;
      joints.insert(j);
      links.insert(robot.joint(j).child_link);
    };
    for (const std::string& j : g->joints) {
      const int index = robot.jointIndex(j);
      if (index >= 0) {
        addJoint(index);
      } else if (std::any_of(srdf.virtual_joints.begin(), srdf.virtual_joints.end(),
                             [&](const SrdfVirtualJoint& v) { return v.name == j; })) {
        virtual_joints.insert(j);
      } else {
        throw InputError(file,
                         "joint '" + j + "' is not in the URDF " + robot.sourceFile().string(),
                         g->line, element);
      }
    }
    for (const std::string& l : g->links) {
      const int index = robot.linkIndex(l);
      if (index < 0) {
        throw InputError(file, "link '" + l + "' is not in the URDF " + robot.sourceFile().string(),
                         g->line, element);
      }
      links.insert(index);
      addJoint(robot.link(index).parent_joint);
    }
    for (const auto& [base_name, tip_name] : g->chains) {
      const int base = robot.linkIndex(base_name), tip = robot.linkIndex(tip_name);
      if (base < 0 || tip < 0) {
        throw InputError(file,
                         "chain " + base_name + " -> " + tip_name + ": link '" +
                             (base < 0 ? base_name : tip_name) + "' is not in the URDF " +
                             robot.sourceFile().string(),
                         g->line, element);
      }
      int l = tip;
      links.insert(tip);
      while (l != base) {
        const int pj = robot.link(l).parent_joint;
        if (pj < 0) {
          throw InputError(file,
                           "chain " + base_name + " -> " + tip_name + ": '" + base_name +
                               "' is not an ancestor of '" + tip_name + "'",
                           g->line, element);
        }
        addJoint(pj);
        l = robot.joint(pj).parent_link;
        links.insert(l);
      }
    }
    for (const std::string& sub : g->subgroups) expand(sub);
    stack.pop_back();
  };
  expand(group);
  SrdfGroupContents out;
  for (int j : joints) {
    const Joint& joint = robot.joint(j);
    if (joint.type != JointType::Fixed && joint.mimic_joint < 0) out.joints.push_back(j);
  }
  out.links.assign(links.begin(), links.end());
  out.virtual_joints.assign(virtual_joints.begin(), virtual_joints.end());
  return out;
}

}  // namespace rsc
