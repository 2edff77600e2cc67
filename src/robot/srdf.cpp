// SRDF planning descriptions: the reader (robot/srdf.hpp has the subset) and toSrdf().

#include "rearrange/robot/srdf.hpp"

#include <tinyxml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "planning_description.hpp"
#include "rearrange/core/decimal.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/xml_bounds.hpp"

namespace rearrange::robot {

bool isSrdfPath(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".srdf") == 0;
}

namespace {

/// Errors that name the file and the element's line.
class SrdfReader {
 public:
  explicit SrdfReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const TiXmlElement* at, const std::string& reason,
                         ErrorKind kind = ErrorKind::Schema) const {
    throw Error(
        kind, source_,
        (at ? "line " + std::to_string(at->Row()) + ": <" + at->ValueStr() + "> " : "") + reason);
  }
  std::string attribute(const TiXmlElement* e, const char* name) const {
    const char* value = e->Attribute(name);
    if (!value || !*value) fail(e, std::string("needs a non-empty attribute '") + name + "'");
    return value;
  }
  double number(const TiXmlElement* e, const char* name) const {
    const std::string text = attribute(e, name);
    const double value = decimalValue(text);
    if (std::isnan(value)) {
      if (namesNonFinite(text))
        fail(e, std::string("attribute '") + name + "' is not finite: '" + text + "'",
             ErrorKind::NonFinite);
      fail(e, std::string("attribute '") + name + "' is not a number in decimal notation: '" +
                  text + "'");
    }
    if (!std::isfinite(value))
      fail(e, std::string("attribute '") + name + "' is not finite: '" + text + "'",
           ErrorKind::NonFinite);
    return value;
  }

 private:
  std::string source_;
};

/// A group as written: its chain (if any) and its joint elements.
struct Group {
  const TiXmlElement* element = nullptr;
  std::string base, tip;
  std::vector<std::string> joints;
};

/// The shortest decimal text (up to 17 significant digits) that reads back as `value`.
std::string formatValue(double value) {
  char text[64];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

/// XML attribute text: the five special characters escaped.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

PlanningDescription readSrdf(const std::string& path) {
  const std::string text = readTextFile(path);
  checkXmlBounds(text, path);
  const SrdfReader r(path);
  TiXmlDocument document;
  document.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (document.Error())
    throw Error(ErrorKind::Parse, path,
                "malformed XML: line " + std::to_string(document.ErrorRow()) + " column " +
                    std::to_string(document.ErrorCol()) + ": " + document.ErrorDesc());
  const TiXmlElement* robot = document.RootElement();
  if (!robot || robot->ValueStr() != "robot")
    throw Error(ErrorKind::Schema, path, "an SRDF's root element must be <robot>");

  PlanningDescription d;
  d.source = path;
  const std::filesystem::path srdf = std::filesystem::absolute(path);
  d.urdf = (srdf.parent_path() / (srdf.stem().string() + ".urdf")).lexically_normal().string();

  std::vector<Group> groups;
  std::vector<const TiXmlElement*> homes;
  static const std::set<std::string> ignored = {"virtual_joint", "end_effector", "passive_joint",
                                                "link_sphere_approximation"};
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string& name = e->ValueStr();
    if (name == "group") {
      Group group;
      group.element = e;
      r.attribute(e, "name");
      for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        if (c->ValueStr() == "chain") {
          if (!group.base.empty()) r.fail(c, "a group may have one chain");
          group.base = r.attribute(c, "base_link");
          group.tip = r.attribute(c, "tip_link");
        } else if (c->ValueStr() == "joint") {
          group.joints.push_back(r.attribute(c, "name"));
        } else {
          r.fail(c, "is not supported in a group (chain and joint elements are)");
        }
      }
      groups.push_back(group);
    } else if (name == "group_state") {
      if (r.attribute(e, "name") == "home") homes.push_back(e);
      r.attribute(e, "group");
    } else if (name == "disable_collisions") {
      const char* reason = e->Attribute("reason");
      d.allowedCollisions.push_back(
          {r.attribute(e, "link1"), r.attribute(e, "link2"), reason ? reason : ""});
    } else if (!ignored.count(name)) {
      r.fail(e,
             "is not supported (group, group_state, disable_collisions are read; "
             "virtual_joint, end_effector, passive_joint, link_sphere_approximation ignored)");
    }
  }

  const Group* planning = nullptr;
  for (const Group& g : groups) {
    if (g.base.empty()) continue;
    if (planning)
      r.fail(g.element, "is a second group with a chain: the planning group must be the only one");
    planning = &g;
  }
  if (!planning)
    throw Error(ErrorKind::Schema, path,
                "no planning group: one <group> must hold a <chain base_link tip_link>");
  d.groupName = planning->element->Attribute("name");
  d.baseLink = planning->base;
  d.tipLink = planning->tip;
  d.joints = planning->joints;

  bool haveHome = false;
  std::set<std::string> seenGroups;
  for (const TiXmlElement* state : homes) {
    const std::string group = state->Attribute("group");
    const bool isPlanning = group == d.groupName;
    bool known = false;
    for (const Group& g : groups) known = known || g.element->Attribute("name") == group;
    if (!known) r.fail(state, "names group '" + group + "', which the file does not define");
    if (!seenGroups.insert(group).second)
      r.fail(state, "is a second home state of group '" + group + "'");
    haveHome = haveHome || isPlanning;
    for (const TiXmlElement* j = state->FirstChildElement(); j; j = j->NextSiblingElement()) {
      if (j->ValueStr() != "joint") r.fail(j, "is not supported in a group_state (joint is)");
      const std::string joint = r.attribute(j, "name");
      std::map<std::string, double>& into = isPlanning ? d.home : d.fixedJoints;
      if (!into.emplace(joint, r.number(j, "value")).second)
        r.fail(j, "gives joint '" + joint + "' a second value");
    }
  }
  if (!haveHome)
    throw Error(ErrorKind::Schema, path,
                "no home: a <group_state name=\"home\" group=\"" + d.groupName + "\"> is needed");
  return d;
}

std::string toSrdf(const RobotSetup& setup, const std::vector<DisabledCollision>& disabled) {
  if (!setup.model || !setup.group)
    throw Error(ErrorKind::InvalidArgument, "setup", "an SRDF needs a robot model and a group");
  const RobotModel& model = *setup.model;
  const PlanningGroup& group = *setup.group;
  const std::string name = setup.groupName.empty() ? "arm" : setup.groupName;
  const Eigen::VectorXd& fixed = group.fixedConfiguration();

  // The group's joints are written out unless the chain alone gives exactly them.
  std::vector<std::string> chainJoints;
  for (int j : model.chain(group.baseLink(), group.tipLink()))
    if (model.joint(j).variable >= 0) chainJoints.push_back(model.joint(j).name);
  std::vector<std::string> others;
  for (int v = 0; v < model.variableCount(); ++v) {
    const std::string& joint = model.joint(model.variableJoints()[v]).name;
    bool inGroup = false;
    for (const std::string& g : group.jointNames()) inGroup = inGroup || g == joint;
    if (!inGroup) others.push_back(joint);
  }

  std::string out = "<?xml version=\"1.0\"?>\n";
  out += "<!-- Planning description of " + escaped(model.name()) +
         " (rearrange robot --write-srdf): the planning\n"
         "     group, its home state, the values the other joints are held at, and the link pairs\n"
         "     whose contact is never reported. -->\n";
  out += "<robot name=\"" + escaped(model.name()) + "\">\n";
  out += "  <group name=\"" + escaped(name) + "\">\n";
  out += "    <chain base_link=\"" + escaped(model.link(group.baseLink()).name) + "\" tip_link=\"" +
         escaped(model.link(group.tipLink()).name) + "\"/>\n";
  if (group.jointNames() != chainJoints)
    for (const std::string& joint : group.jointNames())
      out += "    <joint name=\"" + escaped(joint) + "\"/>\n";
  out += "  </group>\n";
  if (!others.empty()) {
    out += "  <group name=\"" + escaped(name) + "_fixed\">\n";
    for (const std::string& joint : others) out += "    <joint name=\"" + escaped(joint) + "\"/>\n";
    out += "  </group>\n";
  }
  out += "  <group_state name=\"home\" group=\"" + escaped(name) + "\">\n";
  for (int i = 0; i < group.dof(); ++i)
    out += "    <joint name=\"" + escaped(group.jointNames()[i]) + "\" value=\"" +
           formatValue(setup.home[i]) + "\"/>\n";
  out += "  </group_state>\n";
  if (!others.empty()) {
    out += "  <group_state name=\"home\" group=\"" + escaped(name) + "_fixed\">\n";
    for (const std::string& joint : others)
      out += "    <joint name=\"" + escaped(joint) + "\" value=\"" +
             formatValue(fixed[model.joint(model.jointIndex(joint)).variable]) + "\"/>\n";
    out += "  </group_state>\n";
  }
  for (const DisabledCollision& pair : disabled)
    out += "  <disable_collisions link1=\"" + escaped(pair.link1) + "\" link2=\"" +
           escaped(pair.link2) + "\" reason=\"" + escaped(pair.reason) + "\"/>\n";
  out += "</robot>\n";
  return out;
}

}  // namespace rearrange::robot
