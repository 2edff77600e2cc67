// SRDF planning descriptions: the reader (robot/srdf.hpp has the subset) and toSrdf().

#include "rearrange/robot/srdf.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <utility>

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
    return checkedText(e, name, value);
  }
  /// An attribute that may be missing (""), checked as attribute() checks its text.
  std::string optionalAttribute(const TiXmlElement* e, const char* name) const {
    const char* value = e->Attribute(name);
    return value ? checkedText(e, name, value) : std::string();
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
    if (underflows(text, value))  // the command line's rule: `1e-320` was taken
      fail(e, std::string("attribute '") + name + "' is out of range: '" + text + "' is " +
                  underflowReason());
    return value;
  }


 private:
  /// Names and reasons are written back (toSrdf(), reports): XML 1.0 has no form for most
  /// control characters, and ESC reached the terminal.
  std::string checkedText(const TiXmlElement* e, const char* name, const char* value) const {
    for (const char* c = value; *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20 || *c == 0x7f)
        fail(e, std::string("attribute '") + name + "' holds a control character: '" +
                    printable(value) + "'");
    return value;
  }

  std::string source_;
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
  document.Parse(text.c_str());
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
  SrdfContents& c = d.srdf.emplace();

  std::set<std::string> groupNames;
  std::set<std::pair<std::string, std::string>> stateNames;  // (state, group)
  std::vector<std::pair<std::string, std::string>> enabled;
  static const std::set<std::string> ignored = {"link_sphere_approximation", "joint_property"};
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string& name = e->ValueStr();
    if (name == "group") {
      SrdfContents::Group group;
      group.name = r.attribute(e, "name");
      group.line = e->Row();
      if (!groupNames.insert(group.name).second)
        r.fail(e, "is a second group named '" + group.name + "'");
      for (const TiXmlElement* m = e->FirstChildElement(); m; m = m->NextSiblingElement()) {
        const std::string& kind = m->ValueStr();
        if (kind == "chain") {
          // Two chains make no chain: the planning group would have no one base and tip.
          if (!group.chains.empty())
            r.fail(m, "is a second chain of group '" + group.name + "'; a group has one chain");
          group.chains.emplace_back(r.attribute(m, "base_link"), r.attribute(m, "tip_link"));
        } else if (kind == "joint")
          group.joints.push_back(r.attribute(m, "name"));
        else if (kind == "link")
          group.links.push_back(r.attribute(m, "name"));
        else if (kind == "group")
          group.subgroups.push_back(r.attribute(m, "name"));
        else
          r.fail(m, "is not supported in a group (link, joint, chain and group elements are)");
      }
      if (group.chains.empty() && group.joints.empty() && group.links.empty() &&
          group.subgroups.empty())
        r.fail(e, "is empty: a group holds links, joints, a chain or subgroups");
      c.groups.push_back(group);
    } else if (name == "group_state") {
      SrdfContents::State state;
      state.name = r.attribute(e, "name");
      state.group = r.attribute(e, "group");
      state.line = e->Row();
      for (const TiXmlElement* j = e->FirstChildElement(); j; j = j->NextSiblingElement()) {
        if (j->ValueStr() != "joint") r.fail(j, "is not supported in a group_state (joint is)");
        const std::string joint = r.attribute(j, "name");
        for (const auto& [seen, value] : state.values)
          if (seen == joint) r.fail(j, "gives joint '" + joint + "' a second value");
        state.values.emplace_back(joint, r.number(j, "value"));
      }
      // A set, not a scan of the states before: 100 000 states took 11.8 s (quadratic).
      if (!stateNames.emplace(state.name, state.group).second)
        r.fail(e, "is a second state '" + state.name + "' of group '" + state.group + "'");
      c.states.push_back(state);
    } else if (name == "end_effector") {
      const std::string effector = r.attribute(e, "name");
      // MoveIt keys end effectors by name: a second of one name replaces the first unsaid.
      for (const SrdfContents::EndEffector& seen : c.endEffectors)
        if (seen.name == effector)
          r.fail(e, "is a second end effector named '" + effector + "' (the first is on line " +
                        std::to_string(seen.line) + ")");
      // Left out, parent_group is none; given empty (as parent_link may not be), it is a slip.
      if (const char* parentGroup = e->Attribute("parent_group"); parentGroup && !*parentGroup)
        r.fail(e,
               "has an empty attribute 'parent_group': name the group it is attached to, or "
               "leave the attribute out");
      c.endEffectors.push_back({effector, r.attribute(e, "group"), r.attribute(e, "parent_link"),
                                r.optionalAttribute(e, "parent_group"), e->Row()});
    } else if (name == "passive_joint") {
      c.passiveJoints.emplace(r.attribute(e, "name"), e->Row());
    } else if (name == "virtual_joint") {
      const std::string joint = r.attribute(e, "name");
      const std::string type = r.attribute(e, "type");
      if (type != "fixed" && type != "floating" && type != "planar")
        r.fail(e, "has type '" + type + "'; a virtual joint is fixed, floating or planar");
      r.attribute(e, "parent_frame");
      if (!c.virtualJointChild.empty()) r.fail(e, "is a second virtual joint");
      c.virtualJointChild = r.attribute(e, "child_link");
      c.virtualJointName = joint;
      c.virtualJointType = type;
      c.virtualJointLine = e->Row();
    } else if (name == "disable_collisions") {
      const std::string link1 = r.attribute(e, "link1"), link2 = r.attribute(e, "link2");
      if (link1 == link2) r.fail(e, "pairs link '" + link1 + "' with itself");
      d.allowedCollisions.push_back({link1, link2, r.optionalAttribute(e, "reason")});
    } else if (name == "enable_collisions") {
      enabled.emplace_back(r.attribute(e, "link1"), r.attribute(e, "link2"));
      c.enabledLinks.emplace_back(enabled.back().first, e->Row());
      c.enabledLinks.emplace_back(enabled.back().second, e->Row());
    } else if (!ignored.count(name)) {
      r.fail(e,
             "is not supported (group, group_state, end_effector, passive_joint, virtual_joint, "
             "disable_collisions and enable_collisions are read; link_sphere_approximation and "
             "joint_property ignored)");
    }
  }
  // An enabled pair is checked again, wherever in the file it was disabled.
  for (const std::pair<std::string, std::string>& pair : enabled)
    d.allowedCollisions.erase(
        std::remove_if(d.allowedCollisions.begin(), d.allowedCollisions.end(),
                       [&](const PlanningDescription::Pair& p) {
                         return (p.link1 == pair.first && p.link2 == pair.second) ||
                                (p.link1 == pair.second && p.link2 == pair.first);
                       }),
        d.allowedCollisions.end());
  return d;
}

namespace {

/// The SRDF's groups resolved against the URDF: each group's joints, its chains, with lines.
class SrdfResolver {
 public:
  SrdfResolver(const PlanningDescription& d, const RobotModel& model)
      : d_(d), c_(*d.srdf), model_(model) {}

  [[noreturn]] void fail(int line, const std::string& what, const std::string& reason,
                         ErrorKind kind = ErrorKind::Schema) const {
    throw Error(kind, d_.source, "line " + std::to_string(line) + ": " + what + " " + reason);
  }

  const SrdfContents::Group* find(const std::string& name) const {
    for (const SrdfContents::Group& g : c_.groups)
      if (g.name == name) return &g;
    return nullptr;
  }
  /// True when `g` holds the group `name` among its subgroups, at any depth (cycles are refused
  /// before: collect()). Each group is walked once.
  bool holdsSubgroup(const SrdfContents::Group& g, const std::string& name,
                     std::set<std::string>& walked) const {
    for (const std::string& sub : g.subgroups) {
      if (sub == name) return true;
      const SrdfContents::Group* next = find(sub);
      if (next && walked.insert(sub).second && holdsSubgroup(*next, name, walked)) return true;
    }
    return false;
  }
  std::string groupList() const {
    std::string names;
    for (const SrdfContents::Group& g : c_.groups)
      names += (names.empty() ? "'" : ", '") + g.name + "'";
    return names.empty() ? "none" : names;
  }

  int link(const SrdfContents::Group& g, const std::string& name) const {
    const int index = model_.findLink(name);
    if (index < 0)
      fail(g.line, "<group name=\"" + g.name + "\">",
           "names link '" + name + "', which robot '" + model_.source() + "' does not have",
           ErrorKind::UnknownName);
    return index;
  }

  /// Every joint of group `g` (its joints, the parent joint of each of its links, the joints of
  /// its chains and those of its subgroups), by joint index; `chains` collects its chains. A
  /// group already in `collected` adds nothing again (subgroups shared by many groups were
  /// expanded once per path: 40 levels of doubling would take days), and subgroups nest at most
  /// kMaxXmlDepth deep.
  void collect(const SrdfContents::Group& g, std::set<int>& joints,
               std::vector<std::pair<int, int>>& chains, std::vector<std::string>& path,
               std::set<std::string>& collected) const {
    if (std::find(path.begin(), path.end(), g.name) != path.end()) {
      std::string cycle;
      for (const std::string& n : path) cycle += n + " -> ";
      fail(g.line, "<group name=\"" + g.name + "\">", "is its own subgroup: " + cycle + g.name);
    }
    if (collected.count(g.name)) return;
    if (path.size() >= static_cast<std::size_t>(kMaxXmlDepth))
      fail(g.line, "<group name=\"" + g.name + "\">",
           "is a subgroup " + std::to_string(path.size()) + " levels deep, more than the " +
               std::to_string(kMaxXmlDepth) + " subgroups may nest");
    path.push_back(g.name);
    for (const std::string& name : g.joints) {
      // MoveIt's setup assistant lists the virtual joint in a group of joints: a fixed one adds
      // nothing to plan, a moving base is not planned.
      if (name == c_.virtualJointName && model_.findJoint(name) < 0) {
        if (c_.virtualJointType == "fixed") continue;
        fail(g.line,
             "<group name="
             " + g.name + "
             ">",
             "names the " + c_.virtualJointType + " virtual joint '" + name +
                 "': a moving base is not planned; leave it out of the group");
      }
      const int j = model_.findJoint(name);
      if (j < 0)
        fail(g.line, "<group name=\"" + g.name + "\">",
             "names joint '" + name + "', which robot '" + model_.source() + "' does not have",
             ErrorKind::UnknownName);
      joints.insert(j);
    }
    for (const std::string& name : g.links)
      if (const int j = model_.link(link(g, name)).parentJoint; j >= 0) joints.insert(j);
    for (const auto& [base, tip] : g.chains) {
      const int b = link(g, base), t = link(g, tip);
      try {
        for (int j : model_.chain(b, t)) joints.insert(j);
      } catch (const Error& e) {
        fail(g.line, "<group name=\"" + g.name + "\">",
             "has a chain that is not one: " + e.source() + ": " + e.reason());
      }
      chains.emplace_back(b, t);
    }
    for (const std::string& name : g.subgroups) {
      const SrdfContents::Group* sub = find(name);
      if (!sub)
        fail(g.line, "<group name=\"" + g.name + "\">",
             "names subgroup '" + name +
                 "', which the file does not define (groups: " + groupList() + ")");
      collect(*sub, joints, chains, path, collected);
    }
    path.pop_back();
    collected.insert(g.name);
  }

 private:
  const PlanningDescription& d_;
  const SrdfContents& c_;
  const RobotModel& model_;
};

}  // namespace

void resolveSrdf(PlanningDescription& d, const RobotModel& model, const world::RobotFiles& robot,
                 const std::string& tip) {
  const SrdfContents& c = *d.srdf;
  const SrdfResolver r(d, model);
  if (!c.virtualJointChild.empty() && model.findLink(c.virtualJointChild) < 0)
    r.fail(c.virtualJointLine, "<virtual_joint>",
           "names child link '" + c.virtualJointChild + "', which robot '" + model.source() +
               "' does not have",
           ErrorKind::UnknownName);
  // It joins the robot's root to the world; MoveIt skips one of another link without a word.
  if (!c.virtualJointChild.empty() && model.findLink(c.virtualJointChild) != 0)
    r.fail(c.virtualJointLine, "<virtual_joint>",
           "names child link '" + c.virtualJointChild + "', which is not the root link '" +
               model.link(0).name + "' of robot '" + model.source() +
               "' (a virtual joint joins the root to the world; MoveIt skips this one)");

  // Every group names links and joints of the URDF, and none contains itself.
  // One walk for all: a group checked once is not checked again through another.
  {
    std::set<int> joints;
    std::vector<std::pair<int, int>> chains;
    std::vector<std::string> path;
    std::set<std::string> collected;
    for (const SrdfContents::Group& g : c.groups) r.collect(g, joints, chains, path, collected);
  }
  // So do the end effectors and passive joints (an end effector of an unknown group was taken).
  for (const SrdfContents::EndEffector& ee : c.endEffectors) {
    for (const std::string& group : {ee.group, ee.parentGroup})
      if (!group.empty() && !r.find(group))
        r.fail(ee.line, "<end_effector name=\"" + ee.name + "\">",
               "names group '" + group +
                   "', which the file does not define (groups: " + r.groupList() + ")");
    // An end effector is a group attached to another one (the arm it ends): its own group as its
    // parent attaches it to nothing.
    const std::string element = "<end_effector name=\"" + ee.name + "\">";
    if (!ee.parentGroup.empty() && ee.parentGroup == ee.group)
      r.fail(ee.line, element,
             "has group '" + ee.group +
                 "' as its own parent_group; the parent group is the one it is attached to");
    std::set<std::string> walked;
    if (!ee.parentGroup.empty() && r.holdsSubgroup(*r.find(ee.parentGroup), ee.group, walked))
      r.fail(ee.line, element,
             "has parent_group '" + ee.parentGroup + "', which holds its own group '" + ee.group +
                 "' as a subgroup; the parent group is the one it is attached to (the arm), not "
                 "one that holds it");
    // As MoveIt refuses it, whether or not the tip is taken from it (a scene's tcp gives one).
    // A parent link inside the end effector's own group is MoveIt's to take: Universal Robots'
    // MoveIt configuration attaches group 'endeffector' (link tool0) at parent_link tool0.
    if (model.findLink(ee.parentLink) < 0)
      r.fail(ee.line, element,
             "names parent link '" + ee.parentLink + "', which robot '" + model.source() +
                 "' does not have",
             ErrorKind::UnknownName);
  }
  for (const auto& [joint, line] : c.passiveJoints)
    if (model.findJoint(joint) < 0)
      r.fail(line, "<passive_joint name=\"" + joint + "\">",
             "names a joint robot '" + model.source() + "' does not have", ErrorKind::UnknownName);
  // As a disabled pair's links are: an unknown one (a misspelling) enabled nothing.
  for (const auto& [link, line] : c.enabledLinks)
    if (model.findLink(link) < 0)
      r.fail(line, "<enable_collisions>",
             "names link '" + link + "', which robot '" + model.source() + "' does not have",
             ErrorKind::UnknownName);

  // The planning group: the one chosen, else the one group with a chain of its own.
  const SrdfContents::Group* planning = nullptr;
  if (!robot.group.empty()) {
    planning = r.find(robot.group);
    if (!planning)
      throw Error(ErrorKind::Schema, d.source,
                  "has no group '" + robot.group + "' (groups: " + r.groupList() + ")");
  } else {
    for (const SrdfContents::Group& g : c.groups) {
      if (g.chains.empty()) continue;
      if (planning)
        r.fail(g.line, "<group name=\"" + g.name + "\">",
               "is a second group with a chain (the first is '" + planning->name +
                   "'): name the planning group (the scene's robot \"group\")");
      planning = &g;
    }
    if (!planning)
      throw Error(ErrorKind::Schema, d.source,
                  "no planning group: one <group> must hold a <chain base_link tip_link>, or the "
                  "scene's robot \"group\" name one (groups: " +
                      r.groupList() + ")");
  }
  d.groupName = planning->name;
  // An end effector is what the planned chain carries, not the chain itself.
  for (const SrdfContents::EndEffector& ee : c.endEffectors)
    if (ee.group == planning->name)
      r.fail(ee.line, "<end_effector name=\"" + ee.name + "\">",
             "has the planning group '" + planning->name +
                 "' as its group; an end effector is the group the planned chain carries (a "
                 "gripper), attached at the chain's end");

  std::set<int> joints;
  std::vector<std::pair<int, int>> chains;
  std::vector<std::string> path;
  std::set<std::string> collected;
  r.collect(*planning, joints, chains, path, collected);
  const std::string planningElement = "<group name=\"" + planning->name + "\">";
  // A passive joint is not driven: in the planning group it was left out without a word, and
  // the arm moved as if it had one joint less.
  for (int j : joints)
    if (const auto passive = c.passiveJoints.find(model.joint(j).name);
        passive != c.passiveJoints.end())
      r.fail(planning->line, planningElement,
             "is the planning group and holds joint '" + passive->first +
                 "', which is a passive joint (line " + std::to_string(passive->second) +
                 "): a planned joint is driven; take it out of the group or drop the "
                 "passive_joint");
  // A chain with joints listed beside it (as toSrdf() writes a group) plans the joints listed.
  const bool listed = planning->chains.size() == 1 && !planning->joints.empty() &&
                      planning->links.empty() && planning->subgroups.empty();
  d.joints.clear();
  if (listed) {
    d.joints = planning->joints;
  } else {
    for (int j : joints)
      if (model.joint(j).variable >= 0) d.joints.push_back(model.joint(j).name);
  }
  if (d.joints.empty())
    r.fail(planning->line, planningElement,
           "has no joint to plan (its movable joints are fixed or mimic joints)");

  // Base and tip: the chain's; for a group of joints or links, from the root to the child link
  // of its deepest joint, through which every other joint must pass.
  if (chains.size() == 1) {
    d.baseLink = model.link(chains[0].first).name;
    d.tipLink = model.link(chains[0].second).name;
  } else {
    const int deepest = model.jointIndex(d.joints.back());
    const std::vector<int> chain = model.chain(0, model.joint(deepest).childLink);
    for (const std::string& name : d.joints)
      if (std::find(chain.begin(), chain.end(), model.jointIndex(name)) == chain.end())
        r.fail(planning->line, planningElement,
               "is not one chain: joint '" + name + "' is not on the way from the root to '" +
                   model.link(model.joint(deepest).childLink).name + "'");
    d.baseLink = model.link(0).name;
    d.tipLink = model.link(model.joint(deepest).childLink).name;
  }
  // The planned joints are one stretch of the chain: a movable joint between two of them that
  // the group leaves out is held, and what lies beyond it is cut off from the joints before (a
  // group of loose links, l1 and flange around l2, planned j1 and j3 and reached no pose).
  {
    const std::vector<int> chain =
        model.chain(model.linkIndex(d.baseLink), model.linkIndex(d.tipLink));
    const auto planned = [&](int j) {
      return std::find(d.joints.begin(), d.joints.end(), model.joint(j).name) != d.joints.end();
    };
    const auto first = std::find_if(chain.begin(), chain.end(), planned);
    const auto last = std::find_if(chain.rbegin(), chain.rend(), planned).base();
    for (auto j = first; j < last; ++j)
      if (model.joint(*j).variable >= 0 && !planned(*j))
        r.fail(planning->line, planningElement,
               "is not one chain: joint '" + model.joint(*j).name + "' lies between its joints '" +
                   model.joint(*first).name + "' and '" + model.joint(*(last - 1)).name +
                   "' and is not in the group (it would be held, and the links past it cut off "
                   "from the joints before)");
  }
  if (!tip.empty()) {
    d.tipLink = tip;
  } else {
    for (const SrdfContents::EndEffector& ee : c.endEffectors)
      if (ee.parentGroup == planning->name) {
        d.tipLink = ee.parentLink;
        break;
      }
  }

  // Home, and the joints other groups' states hold.
  const std::string homeName = robot.homeState.empty() ? "home" : robot.homeState;
  auto stateOf = [&](const std::string& group, const std::string& name) {
    for (const SrdfContents::State& s : c.states)
      if (s.group == group && s.name == name) return &s;
    return static_cast<const SrdfContents::State*>(nullptr);
  };
  auto statesOf = [&](const std::string& group) {
    std::string names;
    for (const SrdfContents::State& s : c.states)
      if (s.group == group) names += (names.empty() ? "'" : ", '") + s.name + "'";
    return names.empty() ? std::string("none") : names;
  };
  for (const SrdfContents::State& s : c.states)
    if (!r.find(s.group))
      r.fail(s.line, "<group_state name=\"" + s.name + "\">",
             "names group '" + s.group + "', which the file does not define");
  const SrdfContents::State* home = stateOf(planning->name, homeName);
  d.groupElement = "line " + std::to_string(planning->line) + ": " + planningElement;
  if (home)
    d.homeElement =
        "line " + std::to_string(home->line) + ": <group_state name=\"" + home->name + "\">";
  // Home joint values given by the caller (a scene's robot "home": [...]) need no state; the
  // caller applies and checks them (RobotSetup::applyHome), as the scene's own key.
  const bool homeGiven = robot.home.has_value();
  if (!home && !homeGiven)
    throw Error(ErrorKind::Schema, d.source,
                "no home: group '" + planning->name + "' has no <group_state name=\"" + homeName +
                    "\"> (its states: " + statesOf(planning->name) + ")");
  for (const auto& [group, name] : robot.states) {
    // Its joints are planned, not held: the state would change nothing, or hold what it names.
    if (group == planning->name)
      throw Error(ErrorKind::Schema, d.source,
                  "the scene's robot.states names the planning group '" + group + "' (state '" +
                      name + "'): its joints are planned, not held; its start is robot.home");
    if (!r.find(group))
      throw Error(ErrorKind::Schema, d.source,
                  "has no group '" + group + "' for the state '" + name +
                      "' (groups: " + r.groupList() + ")");
    if (!stateOf(group, name))
      throw Error(ErrorKind::Schema, d.source,
                  "group '" + group + "' has no state '" + name +
                      "' (its states: " + statesOf(group) + ")");
  }
  d.home.clear();
  d.fixedJoints.clear();
  d.fixedJointElements.clear();
  // Chosen states after the default ones, so a chosen state's value holds; two chosen states
  // must agree.
  std::map<std::string, const SrdfContents::State*> chosenBy;
  auto hold = [&](const SrdfContents::State& s, bool chosen) {
    for (const auto& [joint, value] : s.values) {
      const int j = model.findJoint(joint);
      if (j < 0)
        r.fail(s.line, "<group_state name=\"" + s.name + "\">",
               "names joint '" + joint + "', which robot '" + model.source() + "' does not have",
               ErrorKind::UnknownName);
      if (!model.joint(j).movable())
        r.fail(s.line, "<group_state name=\"" + s.name + "\">",
               "gives a value to joint '" + joint + "', which is fixed");
      if (std::find(d.joints.begin(), d.joints.end(), joint) != d.joints.end()) {
        if (&s == home) d.home[joint] = value;
        continue;  // another group's state does not move the planning group
      }
      if (chosen) {
        const auto [it, fresh] = chosenBy.emplace(joint, &s);
        if (!fresh && d.fixedJoints[joint] != value)
          r.fail(s.line, "<group_state name=\"" + s.name + "\">",
                 "gives joint '" + joint + "' another value than state '" + it->second->name +
                     "' of group '" + it->second->group + "' (line " +
                     std::to_string(it->second->line) + ")");
      }
      d.fixedJoints[joint] = value;
      d.fixedJointElements[joint] =
          "line " + std::to_string(s.line) + ": <group_state name=\"" + s.name + "\">";
    }
  };
  for (const SrdfContents::Group& g : c.groups)
    if (&g != planning && !robot.states.count(g.name))
      if (const SrdfContents::State* s = stateOf(g.name, homeName)) hold(*s, false);
  if (home) hold(*home, true);
  for (const auto& [group, name] : robot.states) hold(*stateOf(group, name), true);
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
  // No name in the comment, and no "--": XML forbids it there (the option's name had it).
  out += "<!-- Planning description written by `rearrange robot` (option write-srdf): the\n"
         "     planning group, its home state, the values the other joints are held at, and the\n"
         "     link pairs whose contact is never reported. -->\n";
  out += "<robot name=\"" + escaped(model.name()) + "\">\n";
  out += "  <group name=\"" + escaped(name) + "\">\n";
  // The chain ends at a URDF link: a scene's TCP frame is not one (MoveIt refuses it, and a scene
  // without that TCP could not read the file); the scene's tcp puts the tip on it again.
  int tip = group.tipLink();
  while (model.link(tip).addedFrame) tip = model.joint(model.link(tip).parentJoint).parentLink;
  out += "    <chain base_link=\"" + escaped(model.link(group.baseLink()).name) + "\" tip_link=\"" +
         escaped(model.link(tip).name) + "\"/>\n";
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
