#include "rearrange/robot/robot_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/geometry/mesh_loader.hpp"
#include "rearrange/robot/joint_limits.hpp"
#include "world/json_reader.hpp"
#include "world/text.hpp"
#include "rearrange/core/xml_bounds.hpp"

namespace rearrange::robot {

namespace fs = std::filesystem;

const char* toString(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
  }
  return "unknown";
}

Eigen::Isometry3d Joint::motion(double value) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (type) {
    case JointType::Revolute:
    case JointType::Continuous:
      X.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
      break;
    case JointType::Prismatic:
      X.translation() = value * axis;
      break;
    case JointType::Fixed:
      break;
  }
  return X;
}

namespace {

/// Collects urdfdom's error messages (sent through console_bridge) so they can go into the Error.
class MessageCollector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

/// Rejects names with control characters, more collision shapes than kMaxLinkCollisionShapes on
/// a link or pairs of them across links than kMaxCollisionShapePairs, and a joint graph that is
/// not a tree, before urdfdom
/// builds the model: a link that is the child of
/// two joints, or joints that form a loop. urdfdom accepts a loop below the root (and a model
/// walked from the root would then never end), and the shared pointers of a loop are never freed,
/// whether or not urdfdom then fails. XML that does not parse is left to urdfdom to report.
void checkNamesAndJointTree(const std::string& xml, const std::string& source) {
  TiXmlDocument document;
  document.Parse(xml.c_str());
  const TiXmlElement* robot = document.Error() ? nullptr : document.FirstChildElement("robot");
  if (!robot) return;
  const auto attribute = [](const TiXmlElement* joint, const char* element) -> const char* {
    const TiXmlElement* e = joint->FirstChildElement(element);
    return e ? e->Attribute("link") : nullptr;
  };
  struct Parent {
    std::string joint;
    std::string link;
  };
  // Names become labels in every output (trajectory files, CSV, SRDF, pages): a control
  // character in one (CR LF forged CSV rows, ESC reached the terminal) is refused here.
  const auto checkName = [&](const TiXmlElement* e) {
    const char* name = e->Attribute("name");
    if (!name) return;  // urdfdom reports it
    for (const char* c = name; *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20 || *c == 0x7f)
        throw Error(ErrorKind::Robot, source,
                    "line " + std::to_string(e->Row()) + ": the " + e->ValueStr() + " name '" +
                        printable(name) + "' holds a control character");
  };
  checkName(robot);
  for (const char* element : {"link", "joint"})
    for (const TiXmlElement* e = robot->FirstChildElement(element); e;
         e = e->NextSiblingElement(element))
      checkName(e);
  // The collision work grows with the shapes: bounded before urdfdom reads them. A link's shapes
  // are tested against those of every other link, so the pairs across links bound the work.
  std::size_t robotShapes = 0, shapePairs = 0;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    std::size_t shapes = 0;
    for (const TiXmlElement* c = link->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision"))
      ++shapes;
    shapePairs += shapes * robotShapes;
    robotShapes += shapes;
    const std::string at = "line " + std::to_string(link->Row()) + ": link '" +
                           printable(link->Attribute("name") ? link->Attribute("name") : "") + "'";
    if (shapes > kMaxLinkCollisionShapes)
      throw Error(ErrorKind::Robot, source,
                  at + " has " + std::to_string(shapes) + " collision shapes, more than the " +
                      std::to_string(kMaxLinkCollisionShapes) + " a link may have");
    if (shapePairs > kMaxCollisionShapePairs)
      throw Error(ErrorKind::Robot, source,
                  "with " + at + " the robot has " + std::to_string(shapePairs) +
                      " pairs of collision shapes on different links, more than the " +
                      std::to_string(kMaxCollisionShapePairs) +
                      " a robot may have (every collision check tests each pair)");
  }
  std::map<std::string, Parent> parentOf;  // child link -> its parent joint and link
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    const char* parent = attribute(joint, "parent");
    const char* child = attribute(joint, "child");
    if (!name || !parent || !child) continue;  // urdfdom reports it
    const auto [it, fresh] = parentOf.emplace(child, Parent{name, parent});
    if (!fresh)
      throw Error(ErrorKind::Robot, source,
                  "link '" + std::string(child) + "' is the child of joints '" + it->second.joint +
                      "' and '" + name + "' (a URDF is a tree: one parent joint per link)");
  }
  // With one parent per link, a loop is a walk up the parents that comes back to a link of the
  // same walk. Each walk stops at a link an earlier walk went through, so every link is passed
  // once.
  std::map<std::string, std::size_t> walkOf;  // link -> the walk that went through it
  std::size_t walk = 0;
  for (const auto& entry : parentOf) {
    ++walk;
    std::string link = entry.first;
    while (walkOf.emplace(link, walk).second) {
      const auto up = parentOf.find(link);
      if (up == parentOf.end()) break;
      link = up->second.link;
      const auto seen = walkOf.find(link);
      if (seen != walkOf.end() && seen->second == walk)
        throw Error(ErrorKind::Robot, source,
                    "joint '" + up->second.joint + "' closes a kinematic loop through link '" +
                        link + "' (a URDF is a tree)");
    }
  }
}

/// Empties every link's list of child links, so that the model is freed link by link instead of
/// by a recursion as deep as the tree.
void releaseLinks(urdf::ModelInterface& model) {
  for (auto& entry : model.links_)
    if (entry.second) entry.second->child_links.clear();
}

urdf::ModelInterfaceSharedPtr parseQuietly(const std::string& xml, std::string& messages) {
  static std::mutex mutex;  // console_bridge's handler is process-wide
  std::lock_guard<std::mutex> lock(mutex);
  MessageCollector collector;
  console_bridge::useOutputHandler(&collector);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    collector.messages += e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  messages = collector.messages;
  return model;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

/// toIsometry() of an origin whose position lies within kMaxShapeLength of its frame, as every
/// length of a scene does: urdfdom takes any double, and an origin at 1e308 m reached the
/// forward kinematics. `what` names the origin ("joint 'j1'", "link 'a' collision").
Eigen::Isometry3d boundedOrigin(const urdf::Pose& pose, const std::string& what,
                                const std::string& source) {
  for (double c : {pose.position.x, pose.position.y, pose.position.z})
    if (!(std::abs(c) <= geometry::kMaxShapeLength))
      throw Error(ErrorKind::Robot, source,
                  what + " has its origin at " + decimalText(c) + " m, beyond the " +
                      decimalText(geometry::kMaxShapeLength) + " m a robot may span");
  return toIsometry(pose);
}

/// The largest magnitude of an axis component and of a mimic multiplier or offset: as joint
/// limits, a bound far beyond any robot's, so that no product of them overflows (an axis of
/// 1e308 1e308 0 had an infinite norm, passed the zero-axis check and normalised to 0).
constexpr double kMaxJointFactor = 1e6;

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

/// How far below each search directory, and through how many entries in all, a package.xml is
/// looked for: a workspace's `src/<group>/<package>/package.xml` is 3 levels down, and a home
/// directory given by mistake must not be walked whole.
constexpr int kPackageSearchDepth = 6;
constexpr std::size_t kPackageSearchEntries = 200000;
/// How many of the package.xml files that name no package a "not found" error lists.
constexpr std::size_t kSkippedManifestsNamed = 5;

/// The most bytes a package.xml may have: a manifest is a few kilobytes.
constexpr std::uintmax_t kMaxPackageXmlBytes = 1000000;

/// The `<name>` of the package.xml at `path`.
/// @throws Error(Parse or Io, path, why) when it names no package: over kMaxPackageXmlBytes,
///         unreadable, XML that does not parse or the bounds refuse, or no package manifest.
std::string packageName(const fs::path& path) {
  const auto skip = [&](const std::string& why) {
    return Error(ErrorKind::Parse, path.string(), why);
  };
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) throw skip("cannot read its size: " + ec.message());
  if (bytes > kMaxPackageXmlBytes)
    throw skip(std::to_string(bytes) + " bytes, more than the " +
               std::to_string(kMaxPackageXmlBytes) + " a package.xml may have");
  const std::string text = readTextFile(path.string());
  checkXmlBounds(text, path.string(), "a package.xml");
  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error())
    throw skip("line " + std::to_string(document.ErrorRow()) + ": " + document.ErrorDesc());
  const TiXmlElement* root = document.RootElement();
  if (!root || root->ValueStr() != "package") throw skip("its root element is not <package>");
  const TiXmlElement* name = root->FirstChildElement("name");
  std::string value = name && name->GetText() ? name->GetText() : "";
  value.erase(0, value.find_first_not_of(" \t\r\n"));
  value.erase(value.find_last_not_of(" \t\r\n") + 1);
  if (value.empty()) throw skip("its <package> has no <name>");
  return value;
}

}  // namespace

/// package:// URIs resolved as ROS resolves them: by the `<name>` of a package.xml found below a
/// search directory (the caller's, then those of ROS_PACKAGE_PATH), the first directory first.
/// Each directory is walked once, on the first package URI.
class PackageFinder {
 public:
  explicit PackageFinder(const std::vector<std::string>& dirs) : dirs_(dirs) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH"); env && *env) {
      std::string list = env;
      for (std::size_t start = 0; start <= list.size();) {
        const std::size_t colon = std::min(list.find(':', start), list.size());
        if (colon > start) dirs_.push_back(list.substr(start, colon - start));
        start = colon + 1;
      }
    }
  }

  /// The package.xml files the search read (none before a package URI).
  const std::vector<std::string>& manifests() const { return manifests_; }

  /// The file `inside` of `package`, or an Error naming the package and where it was looked for.
  std::string resolve(const std::string& uri, const std::string& package,
                      const std::string& inside) {
    index();
    std::error_code ec;
    if (const auto twice = duplicates_.find(package); twice != duplicates_.end())
      throw Error(ErrorKind::Schema, uri,
                  "package '" + package + "' is named by two package.xml files below one search " +
                      "directory, in " + twice->second +
                      ": which one is meant is not known; remove one or search a narrower "
                      "directory");
    if (const auto it = roots_.find(package); it != roots_.end()) {
      const fs::path file = fs::path(it->second) / inside;
      if (!fs::exists(file, ec))
        throw Error(ErrorKind::MissingMesh, uri,
                    "package '" + package + "' (" + it->second + ") has no file '" + inside + "'");
      return file.string();
    }
    // Without a package.xml: a directory called NAME, or a search directory itself so named. A
    // directory with a package.xml is that package, and answers to its <name> alone (a folder
    // 'arm6' holding package 'arm6_description' took package://arm6 without a word).
    const auto unnamedPackage = [&](const fs::path& root, const fs::path& file) {
      return !fs::exists(root / "package.xml", ec) && fs::exists(file, ec);
    };
    for (const std::string& dir : dirs_) {
      const fs::path nested = fs::path(dir) / package / inside;
      if (unnamedPackage(fs::path(dir) / package, nested)) return nested.string();
      const fs::path self = fs::path(dir) / inside;
      if (fs::path(dir).lexically_normal().filename() == package ||
          fs::path(dir).lexically_normal().parent_path().filename() == package)
        if (unnamedPackage(dir, self)) return self.string();
    }
    std::string searched;
    for (const std::string& dir : dirs_) searched += (searched.empty() ? "" : ", ") + dir;
    // A manifest that names no package may be the one meant: said with why.
    std::string skipped;
    for (std::size_t i = 0; i < skipped_.size() && i < kSkippedManifestsNamed; ++i)
      skipped += (i ? "; " : "") + skipped_[i];
    if (skipped_.size() > kSkippedManifestsNamed)
      skipped += "; and " + std::to_string(skipped_.size() - kSkippedManifestsNamed) + " more";
    throw Error(
        ErrorKind::MissingMesh, uri,
        "package '" + package + "' not found: no package.xml names it below the package " +
            "search directories (" +
            (searched.empty() ? std::string("none given; add the scene's robot \"package_paths\", "
                                            "--package-path or ROS_PACKAGE_PATH")
                              : searched) +
            ")" + (skipped.empty() ? "" : "; skipped as naming no package: " + skipped) +
            // The package may lie in what was never searched: said, not taken for absent.
            (cutOffIn_.empty()
                 ? ""
                 : "; the search was cut off after " + std::to_string(kPackageSearchEntries) +
                       " entries (the most it reads), in " + cutOffIn_ +
                       ", so what lies beyond was not searched: give narrower package "
                       "directories"));
  }

 private:
  void index() {
    if (indexed_) return;
    indexed_ = true;
    std::size_t entries = 0;
    for (const std::string& dir : dirs_) {
      std::map<std::string, std::string> inDir;  ///< the packages found below `dir`
      std::error_code ec;
      fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
      for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (++entries > kPackageSearchEntries) {
          cutOffIn_ = dir;
          return;
        }
        const fs::path& path = it->path();
        const bool hidden = path.filename().string().rfind('.', 0) == 0;
        if (it.depth() >= kPackageSearchDepth || (hidden && it->is_directory(ec)))
          it.disable_recursion_pending();
        if (path.filename() == "package.xml" && it->is_regular_file(ec)) {
          manifests_.push_back(path.string());
          std::string name;
          try {
            name = packageName(path);
          } catch (const Error& e) {
            skipped_.push_back(path.string() + " (" + e.reason() + ")");
            continue;
          }
          // A first search directory overlays the later ones (as ROS_PACKAGE_PATH does); two
          // packages of one name below one directory are ambiguous (rospack warns).
          const std::string root = path.parent_path().string();
          const auto [first, fresh] = inDir.emplace(name, root);
          if (!fresh && roots_.at(name) == first->second)
            duplicates_.emplace(name, first->second + " and " + root);
          roots_.emplace(name, root);
        }
      }
    }
  }

  std::vector<std::string> dirs_;
  std::map<std::string, std::string> roots_;  ///< package name -> its directory
  /// package name -> the two directories below one search directory that hold it
  std::map<std::string, std::string> duplicates_;
  std::vector<std::string> manifests_;       ///< every package.xml read
  std::vector<std::string> skipped_;  ///< "PATH (why)" of each that names no package
  std::string cutOffIn_;  ///< the directory being searched when kPackageSearchEntries ran out
  bool indexed_ = false;
};

namespace {

std::string resolveMeshPath(const std::string& filename, const std::string& baseDirectory,
                            PackageFinder& packages) {
  if (startsWith(filename, "package://")) {
    const std::string rest = filename.substr(10);
    const std::size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    // A package URI names a file inside its package: "..", or an absolute path (which the join
    // below would take as it is), would reach any file on the machine.
    bool leaves = package.empty() || package == "." || package == ".." ||
                  fs::path(inside).has_root_path();
    for (const fs::path& part : fs::path(inside)) leaves = leaves || part == "..";
    if (leaves)
      throw Error(ErrorKind::Schema, filename,
                  "a package URI names a package and a file inside it ('package://NAME/PATH'); "
                  "'..', an absolute path or an empty name would leave the package");
    return packages.resolve(filename, package, inside);
  }
  std::string path = startsWith(filename, "file://") ? filename.substr(7) : filename;
  if (fs::path(path).is_relative()) path = (fs::path(baseDirectory) / path).string();
  return path;
}

/// Every dimension of a box, sphere or cylinder lies in the range a scene's shapes do
/// ([kMinShapeLength, kMaxShapeLength] m): urdfdom takes any double, and a radius of 1e300 or
/// 1e-320 reached the collision checker. A mesh's vertices are bounded by loadMesh().
void checkDimensions(const geometry::Shape& shape, const std::string& source,
                     const std::string& link) {
  const auto check = [&](const std::string& what, double value) {
    if (!(value >= geometry::kMinShapeLength && value <= geometry::kMaxShapeLength))
      throw Error(ErrorKind::Robot, source,
                  "link '" + link + "' collision: " + what + " " +
                      outOfRange(value, geometry::kMinShapeLength, geometry::kMaxShapeLength) +
                      " m");
  };
  switch (shape.kind) {
    case geometry::ShapeKind::Box:
      for (int i = 0; i < 3; ++i) check(std::string("box size ") + "xyz"[i], shape.size[i]);
      return;
    case geometry::ShapeKind::Sphere:
      check("sphere radius", shape.radius);
      return;
    case geometry::ShapeKind::Cylinder:
      check("cylinder radius", shape.radius);
      check("cylinder length", shape.length);
      return;
    case geometry::ShapeKind::Capsule:  // not a URDF geometry
    case geometry::ShapeKind::Mesh:
      return;
  }
}

/// The shape of `g`; a mesh's triangles are counted in `robotTriangles`.
geometry::Shape toShape(const urdf::Geometry& g, const std::string& baseDirectory,
                        PackageFinder& packages, geometry::TriangleTally& robotTriangles) {
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      return geometry::Shape::sphere(static_cast<const urdf::Sphere&>(g).radius);
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(g).dim;
      return geometry::Shape::box(Eigen::Vector3d(d.x, d.y, d.z));
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      return geometry::Shape::cylinder(c.radius, c.length);
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      const auto mesh = geometry::loadMesh(resolveMeshPath(m.filename, baseDirectory, packages),
                                           Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z));
      robotTriangles.add(*mesh);
      return geometry::Shape::fromMesh(mesh);
    }
  }
  throw Error(ErrorKind::Parse, "geometry", "unknown URDF geometry type");
}

/// The self-collision work of a robot's shapes, counted as they are read, link after link: each
/// shape pairs with every shape of the links read before (kMaxCollisionPairTriangles). Refused as
/// soon as a shape takes it beyond the bound, before the meshes after it are loaded.
class CollisionPairWork {
 public:
  void addShape(const geometry::Shape& shape, const std::string& link, const std::string& source) {
    const std::size_t triangles = shape.kind == geometry::ShapeKind::Mesh
                                      ? shape.mesh->triangles.size()
                                      : kPrimitiveCollisionTriangles;
    work_ += triangles * earlierShapes_ + earlierTriangles_;
    linkShapes_ += 1;
    linkTriangles_ += triangles;
    if (work_ > kMaxCollisionPairTriangles)
      throw Error(ErrorKind::Robot, source,
                  "with a collision shape of link '" + link + "' (" + std::to_string(triangles) +
                      " triangles) the pairs of shapes on different links hold " +
                      std::to_string(work_) + " triangles together (each pair counts both), " +
                      "more than the " + std::to_string(kMaxCollisionPairTriangles) +
                      " a robot may have (every self-collision check tests each pair; a " +
                      "primitive counts as " + std::to_string(kPrimitiveCollisionTriangles) + ")");
  }
  void endLink() {
    earlierShapes_ += linkShapes_;
    earlierTriangles_ += linkTriangles_;
    linkShapes_ = linkTriangles_ = 0;
  }

 private:
  std::size_t work_ = 0, earlierShapes_ = 0, earlierTriangles_ = 0;
  std::size_t linkShapes_ = 0, linkTriangles_ = 0;
};

/// Replaces each cylinder that has two spheres of its radius centred on its end faces by one
/// capsule (FCL's capsule test is exact and cheaper than three shapes).
void mergeCapsules(std::vector<geometry::PlacedShape>& shapes) {
  using geometry::ShapeKind;
  const double tol = 1e-6;
  for (std::size_t c = 0; c < shapes.size(); ++c) {
    if (shapes[c].shape.kind != ShapeKind::Cylinder) continue;
    const geometry::PlacedShape& cyl = shapes[c];
    const Eigen::Vector3d ends[2] = {cyl.X_FS * Eigen::Vector3d(0, 0, 0.5 * cyl.shape.length),
                                     cyl.X_FS * Eigen::Vector3d(0, 0, -0.5 * cyl.shape.length)};
    int found[2] = {-1, -1};
    for (std::size_t s = 0; s < shapes.size(); ++s) {
      const geometry::PlacedShape& sph = shapes[s];
      if (sph.shape.kind != ShapeKind::Sphere ||
          std::abs(sph.shape.radius - cyl.shape.radius) > tol)
        continue;
      for (int e = 0; e < 2; ++e)
        if (found[e] < 0 && (sph.X_FS.translation() - ends[e]).norm() < tol) {
          found[e] = static_cast<int>(s);
          break;
        }
    }
    if (found[0] < 0 || found[1] < 0) continue;
    shapes[c].shape = geometry::Shape::capsule(cyl.shape.radius, cyl.shape.length);
    const int hi = std::max(found[0], found[1]), lo = std::min(found[0], found[1]);
    shapes.erase(shapes.begin() + hi);
    shapes.erase(shapes.begin() + lo);
    c = static_cast<std::size_t>(-1);  // indices moved: scan again from the start
  }
}

}  // namespace

/// Builds a RobotModel from a parsed urdfdom model.
class UrdfReader {
 public:
  static RobotModel read(const urdf::ModelInterface& urdf, const std::string& source,
                         const std::string& baseDirectory,
                         const std::vector<std::string>& packageDirs) {
    PackageFinder packages(packageDirs);
    RobotModel model;
    model.name_ = urdf.getName();
    model.source_ = source;
    const urdf::LinkConstSharedPtr root = urdf.getRoot();
    if (!root) throw Error(ErrorKind::Parse, source, "the URDF has no root link");
    if (urdf.links_.size() > kMaxRobotLinks)
      throw Error(ErrorKind::Robot, source,
                  "the robot has " + std::to_string(urdf.links_.size()) + " links, more than the " +
                      std::to_string(kMaxRobotLinks) +
                      " a robot may have (every check walks them all)");

    // Depth-first from the root, parents before children, with a stack of its own (a chain of
    // links may be longer than the call stack is deep). Each link's child joints are numbered as
    // their child links are reached, so joints are in the order of their child links.
    struct Pending {
      const urdf::Link* link;
      const urdf::Joint* parentJoint;
      int parentLink;
    };
    std::vector<Pending> stack{{root.get(), nullptr, -1}};
    geometry::TriangleTally robotTriangles("robot", kMaxRobotTriangles);
    CollisionPairWork pairWork;
    while (!stack.empty()) {
      const Pending next = stack.back();
      stack.pop_back();
      const urdf::Link& ul = *next.link;
      const int index = static_cast<int>(model.links_.size());
      int parentJoint = -1;
      if (next.parentJoint) {
        parentJoint = addJoint(model, *next.parentJoint, next.parentLink, source);
        model.links_[static_cast<std::size_t>(next.parentLink)].childJoints.push_back(parentJoint);
        model.joints_[static_cast<std::size_t>(parentJoint)].childLink = index;
      }
      Link link;
      link.name = ul.name;
      link.parentJoint = parentJoint;
      for (const urdf::CollisionSharedPtr& c : ul.collision_array) {
        if (!c || !c->geometry) continue;
        geometry::PlacedShape placed;
        try {
          placed.shape = toShape(*c->geometry, baseDirectory, packages, robotTriangles);
        } catch (const Error& e) {
          // A mesh's error names the mesh; the user needs the URDF and the link that named it.
          throw Error(e.kind(), source,
                      "link '" + ul.name + "' collision mesh '" + e.source() + "': " + e.reason());
        }
        checkDimensions(placed.shape, source, ul.name);
        placed.X_FS = boundedOrigin(c->origin, "link '" + ul.name + "' collision", source);
        placed.name = ul.name;
        geometry::checkShape(placed.shape, ul.name + " collision");
        pairWork.addShape(placed.shape, ul.name, source);
        link.collision.push_back(std::move(placed));
      }
      pairWork.endLink();
      mergeCapsules(link.collision);
      model.links_.push_back(std::move(link));
      model.linkByName_[ul.name] = index;
      for (auto uj = ul.child_joints.rbegin(); uj != ul.child_joints.rend(); ++uj) {
        const urdf::LinkConstSharedPtr child = urdf.getLink((*uj)->child_link_name);
        if (!child)
          throw Error(ErrorKind::Robot, source,
                      "joint '" + (*uj)->name + "' names an unknown child link '" +
                          (*uj)->child_link_name + "'");
        stack.push_back(Pending{child.get(), uj->get(), index});
      }
    }

    // Joints were numbered in visiting order, which is also the order of their child links.
    for (Joint& joint : model.joints_) {
      if (!joint.movable()) continue;
      const urdf::JointConstSharedPtr uj = urdf.getJoint(joint.name);
      if (uj->mimic) {
        const auto master = model.jointByName_.find(uj->mimic->joint_name);
        // Whether the master mimics is asked of the URDF, which knows every joint: the model
        // knows only those before this one, and a mimic of a mimic named first was taken.
        if (master == model.jointByName_.end() || !model.joints_[master->second].movable() ||
            urdf.getJoint(uj->mimic->joint_name)->mimic ||
            master->second == model.jointByName_[joint.name])
          throw Error(ErrorKind::Robot, source,
                      "joint '" + joint.name + "' mimics '" + uj->mimic->joint_name +
                          "', which is not a movable, non-mimic joint");
        if (!(std::abs(uj->mimic->multiplier) <= kMaxJointFactor &&
              std::abs(uj->mimic->offset) <= kMaxJointFactor))
          throw Error(ErrorKind::Robot, source,
                      "joint '" + joint.name + "' mimics '" + uj->mimic->joint_name +
                          "' with a multiplier or offset beyond " +
                          decimalText(kMaxJointFactor) + " in magnitude");
        joint.mimicJoint = master->second;
        joint.mimicMultiplier = uj->mimic->multiplier;
        joint.mimicOffset = uj->mimic->offset;
      } else {
        joint.variable = static_cast<int>(model.variableJoints_.size());
        model.variableJoints_.push_back(model.jointByName_[joint.name]);
      }
    }
    model.packageFiles_ = packages.manifests();
    return model;
  }

 private:
  static int addJoint(RobotModel& model, const urdf::Joint& uj, int parentLink,
                      const std::string& source) {
    Joint joint;
    joint.name = uj.name;
    joint.parentLink = parentLink;
    joint.X_PJ = boundedOrigin(uj.parent_to_joint_origin_transform, "joint '" + uj.name + "'",
                               source);
    switch (uj.type) {
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::Prismatic;
        break;
      case urdf::Joint::FIXED:
        joint.type = JointType::Fixed;
        break;
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
        throw Error(ErrorKind::Robot, source,
                    "joint '" + uj.name + "' is " +
                        (uj.type == urdf::Joint::FLOATING ? "floating" : "planar") +
                        "; only revolute, continuous, prismatic and fixed joints are supported");
      default:
        throw Error(ErrorKind::Robot, source, "joint '" + uj.name + "' has an unknown type");
    }
    if (joint.movable()) {
      const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      if (!(axis.cwiseAbs().maxCoeff() <= kMaxJointFactor))
        throw Error(ErrorKind::Robot, source,
                    "joint '" + uj.name + "' has an axis component beyond " +
                        decimalText(kMaxJointFactor) + " in magnitude");
      if (axis.norm() < 1e-9)
        throw Error(ErrorKind::Robot, source, "joint '" + uj.name + "' has a zero axis");
      joint.axis = axis.normalized();
    }
    if (joint.type == JointType::Continuous) {
      joint.lower = -std::numeric_limits<double>::infinity();
      joint.upper = std::numeric_limits<double>::infinity();
    } else if (joint.movable() && uj.limits) {
      joint.lower = uj.limits->lower;
      joint.upper = uj.limits->upper;
      // Limits as large as 1e308 span an infinite interval: bounded as the JSON files' numbers.
      for (const double limit : {joint.lower, joint.upper})
        if (!(std::abs(limit) <= world::JsonReader::kMaxMagnitude))
          throw Error(ErrorKind::Robot, source,
                      "joint '" + uj.name + "' has limit " + decimalText(limit) +
                          "; a limit's magnitude must be at most " +
                          decimalText(world::JsonReader::kMaxMagnitude));
      if (!(joint.lower <= joint.upper))
        throw Error(ErrorKind::Robot, source,
                    "joint '" + uj.name + "' has lower limit above its upper limit");
    }
    if (uj.limits) joint.velocity = uj.limits->velocity;
    // 0 stands for "no limit" (a joint without <limit>): a limit of 0 or below given in the file
    // would be taken as none, and timed trajectories would move the joint without bound.
    if (joint.movable() && uj.limits && !(joint.velocity > 0.0))
      throw Error(ErrorKind::Robot, source,
                  "joint '" + uj.name + "': velocity limit " + decimalText(joint.velocity) +
                      "; a <limit> must give a velocity above 0");
    if (joint.movable() && uj.limits &&
        !(joint.velocity >= kMinJointRate && joint.velocity <= kMaxJointRate))
      throw Error(ErrorKind::Robot, source,
                  "joint '" + uj.name + "': velocity limit " +
                      outOfRange(joint.velocity, kMinJointRate, kMaxJointRate));
    const int index = static_cast<int>(model.joints_.size());
    model.joints_.push_back(std::move(joint));
    model.jointByName_[uj.name] = index;
    return index;
  }
};

RobotModel RobotModel::loadUrdf(const std::string& path,
                                const std::vector<std::string>& packageDirs) {
  const std::string text = readTextFile(path);
  std::error_code ec;
  const fs::path dir = fs::absolute(path, ec).parent_path();
  return parseUrdf(text, path, dir.string(), packageDirs);
}

RobotModel RobotModel::parseUrdf(const std::string& xml, const std::string& source,
                                 const std::string& baseDirectory,
                                 const std::vector<std::string>& packageDirs) {
  checkXmlBounds(xml, source);
  checkNamesAndJointTree(xml, source);
  std::string messages;
  const urdf::ModelInterfaceSharedPtr urdf = parseQuietly(xml, messages);
  const auto malformed = [&] {
    return Error(ErrorKind::Parse, source,
                 "malformed URDF" + (messages.empty() ? std::string() : ": " + messages));
  };
  if (!urdf) throw malformed();
  struct Release {
    urdf::ModelInterface& model;
    ~Release() { releaseLinks(model); }
  } release{*urdf};
  // urdfdom reports an element it cannot read (a radius "nan", "inf" or "abc") and drops it: the
  // link would have no collision shape, so any error it reports refuses the file.
  if (!messages.empty()) throw malformed();
  return UrdfReader::read(*urdf, source, baseDirectory, packageDirs);
}

int RobotModel::findLink(const std::string& name) const {
  const auto it = linkByName_.find(name);
  return it == linkByName_.end() ? -1 : it->second;
}

int RobotModel::findJoint(const std::string& name) const {
  const auto it = jointByName_.find(name);
  return it == jointByName_.end() ? -1 : it->second;
}

int RobotModel::linkIndex(const std::string& name) const {
  const int index = findLink(name);
  if (index < 0)
    throw Error(ErrorKind::UnknownName, name, "no such link in robot '" + source_ + "'");
  return index;
}

int RobotModel::jointIndex(const std::string& name) const {
  const int index = findJoint(name);
  if (index < 0)
    throw Error(ErrorKind::UnknownName, name, "no such joint in robot '" + source_ + "'");
  return index;
}

Eigen::VectorXd RobotModel::configuration(const std::map<std::string, double>& values) const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(variableCount());
  std::vector<bool> given(static_cast<std::size_t>(variableCount()), false);
  for (const auto& [name, value] : values) {
    const Joint& joint = joints_[jointIndex(name)];
    if (!joint.movable())
      throw Error(ErrorKind::InvalidArgument, name, "joint is fixed and takes no value");
    if (!std::isfinite(value))
      throw Error(ErrorKind::InvalidArgument, name, "joint value is not finite");
    if (joint.variable >= 0) {
      q[joint.variable] = value;
      given[joint.variable] = true;
    }
  }
  // A mimic joint's value sets its master's, unless the master has one: then they must agree.
  for (const auto& [name, value] : values) {
    const Joint& joint = joints_[jointIndex(name)];
    if (joint.variable >= 0) continue;
    const Joint& master = joints_[joint.mimicJoint];
    if (!given[master.variable] && joint.mimicMultiplier != 0.0) {
      q[master.variable] = (value - joint.mimicOffset) / joint.mimicMultiplier;
      given[master.variable] = true;
    }
    const double follows = jointValue(jointIndex(name), q);
    if (!(std::abs(follows - value) <= 1e-9))
      throw Error(ErrorKind::InvalidArgument, name,
                  "mimic joint's value " + decimalText(value) + " is not the one joint '" +
                      master.name + "' gives it (" + decimalText(follows) + ")");
  }
  return q;
}

double RobotModel::jointValue(int joint, const Eigen::VectorXd& q) const {
  const Joint& j = joints_[joint];
  if (j.variable >= 0) return q[j.variable];
  if (j.mimicJoint >= 0)
    return j.mimicMultiplier * q[joints_[j.mimicJoint].variable] + j.mimicOffset;
  return 0.0;
}

std::vector<Eigen::Isometry3d> RobotModel::forwardKinematics(const Eigen::VectorXd& q) const {
  if (q.size() != variableCount())
    throw Error(ErrorKind::InvalidArgument, "q",
                "joint vector has " + std::to_string(q.size()) + " values, robot '" + name_ +
                    "' has " + std::to_string(variableCount()));
  std::vector<Eigen::Isometry3d> X_WL(links_.size(), Eigen::Isometry3d::Identity());
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    X_WL[joint.childLink] =
        X_WL[joint.parentLink] * joint.X_PJ * joint.motion(jointValue(static_cast<int>(j), q));
  }
  return X_WL;
}

RobotModel RobotModel::withFrame(const std::string& name, const std::string& parent,
                                 const Eigen::Isometry3d& X_PF) const {
  const int parentLink = linkIndex(parent);
  if (findLink(name) >= 0 || findJoint(name) >= 0)
    throw Error(ErrorKind::Robot, name,
                "robot '" + source_ + "' already has a link or joint of this name");
  RobotModel model = *this;
  const int link = static_cast<int>(model.links_.size());
  const int joint = static_cast<int>(model.joints_.size());
  Joint fixed;
  fixed.name = name;
  fixed.parentLink = parentLink;
  fixed.childLink = link;
  fixed.X_PJ = X_PF;
  model.joints_.push_back(fixed);
  model.jointByName_[name] = joint;
  Link frame;
  frame.name = name;
  frame.parentJoint = joint;
  frame.addedFrame = true;
  model.links_.push_back(frame);
  model.linkByName_[name] = link;
  model.links_[static_cast<std::size_t>(parentLink)].childJoints.push_back(joint);
  return model;
}

std::vector<int> RobotModel::chain(int base, int tip) const {
  std::vector<int> joints;
  int link = tip;
  while (link != base) {
    const int j = links_.at(link).parentJoint;
    if (j < 0)
      throw Error(
          ErrorKind::Robot, links_.at(tip).name,
          "link is not below link '" + links_.at(base).name + "' in robot '" + source_ + "'");
    joints.push_back(j);
    link = joints_[j].parentLink;
  }
  return {joints.rbegin(), joints.rend()};
}

}  // namespace rearrange::robot
