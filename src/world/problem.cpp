#include "rearrange/world/problem.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/fnv_hash.hpp"
#include "rearrange/world/json_text.hpp"
#include "text.hpp"
#include "world/json_reader.hpp"

namespace rearrange::world {

namespace {

namespace fs = std::filesystem;

const char* const kEnds[2] = {"start", "goal"};

/// {"x", "y", "z" (optional), "yaw" (optional)} for an object of `type`.
Eigen::Isometry3d readPlacement(const JsonReader& r, const Scene& scene, TypeId type) {
  r.allowOnly({"x", "y", "z", "yaw"});
  const Eigen::Vector2d xy(r.field("x").number(), r.field("y").number());
  const double yaw = r.has("yaw") ? r.field("yaw").number() : 0.0;
  if (r.has("z")) return makePlacement(xy.x(), xy.y(), r.field("z").number(), yaw);
  const std::vector<int> under = scene.regionsUnder(type, xy);
  if (under.empty())
    r.fail(ErrorKind::OffSurface, "no support surface lies under (" + decimalText(xy.x()) + ", " +
                                      decimalText(xy.y()) + ") for a '" + scene.type(type).name +
                                      "'");
  const SupportRegion& first = scene.regions[static_cast<std::size_t>(under.front())];
  for (int i : under) {
    const SupportRegion& other = scene.regions[static_cast<std::size_t>(i)];
    if (std::abs(other.z - first.z) > kSurfaceTolerance)
      r.fail(ErrorKind::Schema, "give z: surfaces at several heights lie under this point ('" +
                                    first.name + "' at " + decimalText(first.z) + ", '" +
                                    other.name + "' at " + decimalText(other.z) + ")");
  }
  return makePlacement(xy.x(), xy.y(), first.z, yaw);
}

std::string objectPath(std::size_t i) { return "objects[" + std::to_string(i) + "]"; }

/// Rounds to 1e-6 without a negative zero, for a text that does not depend on noise.
double canonical(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}

}  // namespace

Problem Problem::load(const std::string& path) { return parse(readTextFile(path), path); }

bool Problem::isProblemFile(const std::string& path) {
  const nlohmann::json document = readJsonFile(path);
  return document.is_object() && document.contains("objects");
}

Problem Problem::parse(const std::string& text, const std::string& path) {
  const nlohmann::json document = parseJson(text, path);
  const JsonReader root(document, path);
  root.allowOnly({"scene", "objects"});
  Problem problem;
  problem.source = path;
  fs::path scenePath(root.field("scene").string());
  if (scenePath.is_relative()) scenePath = fs::path(path).parent_path() / scenePath;
  const std::string sceneFile = scenePath.lexically_normal().string();
  try {
    problem.scene = std::make_shared<const Scene>(Scene::load(sceneFile));
  } catch (const Error& e) {
    // An error of the scene file itself says that it was read as this problem's scene (a
    // problem naming itself as its scene was told of an unknown field 'objects').
    if (e.source() != sceneFile) throw;
    throw Error(e.kind(), sceneFile, e.reason() + " (the scene of problem " + path + ")");
  }
  const Scene& scene = *problem.scene;

  const JsonReader objects = root.field("objects");
  for (const JsonReader& item : objects.elements()) {
    item.allowOnly({"name", "type", "start", "goal"});
    ProblemObject object;
    object.name = item.field("name").string();
    const JsonReader typeField = item.field("type");
    const std::string typeName = typeField.string();
    object.type = scene.findType(typeName);
    if (object.type == kInvalidId) {
      std::string known;
      for (const ObjectType& t : scene.types) known += (known.empty() ? "'" : ", '") + t.name + "'";
      typeField.fail(ErrorKind::UnknownName, "unknown object type '" + typeName + "' (scene '" +
                                                 scene.name + "' has " + known + ")");
    }
    object.start = readPlacement(item.field("start"), scene, object.type);
    object.goal = readPlacement(item.field("goal"), scene, object.type);
    problem.objects.push_back(std::move(object));
  }
  problem.validate();
  return problem;
}

void Problem::validate() const {
  const std::string file = source.empty() ? std::string("problem") : source;
  const auto fail = [&](ErrorKind kind, const std::string& reason) {
    throw Error(kind, file, reason);
  };
  if (!scene) fail(ErrorKind::InvalidArgument, "the problem has no scene");
  if (objects.empty()) fail(ErrorKind::Schema, "objects: the problem has no object");
  if (objects.size() > kMaxObjects)
    fail(ErrorKind::Schema, "objects: the problem has " + std::to_string(objects.size()) +
                                " objects, more than the " + std::to_string(kMaxObjects) +
                                " a problem may hold");

  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ProblemObject& o = objects[i];
    if (o.name.empty()) fail(ErrorKind::Schema, objectPath(i) + ".name: the name is empty");
    if (const auto [it, fresh] = names.emplace(o.name, i); !fresh)
      fail(ErrorKind::Schema, objectPath(i) + ".name: duplicate object name '" + o.name +
                                  "' (also " + objectPath(it->second) + ")");
    if (o.type < 0 || static_cast<std::size_t>(o.type) >= scene->types.size())
      fail(ErrorKind::InvalidArgument,
           objectPath(i) + ".type: type id " + std::to_string(o.type) + " is out of range");
    for (int end = 0; end < 2; ++end) {
      const Eigen::Isometry3d& X_WO = end == 0 ? o.start : o.goal;
      const std::string what = objectPath(i) + "." + kEnds[end] + ": '" + o.name + "' at " +
                               formatPosition(X_WO.translation());
      if (scene->supportRegionOf(o.type, X_WO) < 0) {
        std::string hint;
        for (int r : scene->regionsUnder(o.type, X_WO.translation().head<2>()))
          hint += std::string(hint.empty() ? " (surfaces under it: " : ", ") + "'" +
                  scene->regions[static_cast<std::size_t>(r)].name + "' at z " +
                  decimalText(scene->regions[static_cast<std::size_t>(r)].z);
        fail(ErrorKind::OffSurface, what + " rests on no support surface" +
                                        (hint.empty() ? " (none lies under it)" : hint + ")"));
      }
      if (const int hit = scene->obstacleHit(o.type, X_WO); hit >= 0)
        fail(ErrorKind::Overlap, what + " touches static obstacle '" +
                                     scene->obstacles[static_cast<std::size_t>(hit)].name + "'");
    }
  }
  for (int end = 0; end < 2; ++end)
    for (std::size_t i = 0; i < objects.size(); ++i)
      for (std::size_t j = i + 1; j < objects.size(); ++j) {
        const ProblemObject& a = objects[i];
        const ProblemObject& b = objects[j];
        if (scene->objectsOverlap(a.type, end == 0 ? a.start : a.goal, b.type,
                                  end == 0 ? b.start : b.goal))
          fail(ErrorKind::Overlap, objectPath(i) + "." + kEnds[end] + " and " + objectPath(j) +
                                       "." + kEnds[end] + ": '" + a.name + "' and '" + b.name +
                                       "' overlap at their " + kEnds[end] + " poses");
      }
}

void Problem::checkReachable(const PosePool::ReachableFn& reachable) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (int end = 0; end < 2; ++end) {
      const ProblemObject& o = objects[i];
      const Eigen::Isometry3d& X_WO = end == 0 ? o.start : o.goal;
      if (!reachable(o.type, X_WO))
        throw Error(ErrorKind::Unreachable, source.empty() ? std::string("problem") : source,
                    objectPath(i) + "." + kEnds[end] + ": '" + o.name + "' at " +
                        formatPosition(X_WO.translation()) +
                        " is unreachable: no grasp has a collision-free IK solution");
    }
}

std::string Problem::fingerprint() const {
  std::string text;
  char buffer[64];
  for (const ProblemObject& o : objects) {
    text += o.name + "|" + (scene ? scene->type(o.type).name : std::to_string(o.type));
    for (const Eigen::Isometry3d* X : {&o.start, &o.goal}) {
      const Eigen::Vector3d p = X->translation();
      std::snprintf(buffer, sizeof buffer, "|%.6f,%.6f,%.6f,%.6f", canonical(p.x()),
                    canonical(p.y()), canonical(p.z()), canonical(placementYaw(*X)));
      text += buffer;
    }
    text += "\n";
  }
  std::snprintf(buffer, sizeof buffer, "%016" PRIx64,
                Fnv1a().bytes(text.data(), text.size()).value());
  return buffer;
}

Instance Problem::toInstance(PosePool& pool) const {
  const std::string file = source.empty() ? std::string("problem") : source;
  if (!scene) throw Error(ErrorKind::InvalidArgument, file, "the problem has no scene");
  const Scene& poolScene = pool.scene();
  bool sameScene = &poolScene == scene.get();
  if (!sameScene && poolScene.types.size() == scene->types.size() &&
      poolScene.source == scene->source && !scene->source.empty()) {
    sameScene = true;
    for (std::size_t t = 0; t < scene->types.size(); ++t)
      sameScene &= poolScene.types[t].name == scene->types[t].name;
  }
  if (!sameScene)
    throw Error(ErrorKind::Mismatch, file,
                "the pose pool is of scene '" + poolScene.name + "' (" + poolScene.source +
                    "), the problem of scene '" + scene->name + "' (" + scene->source + ")");
  Instance instance;
  std::vector<PoseId> start, goal;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ProblemObject& o = objects[i];
    instance.objectTypes.push_back(o.type);
    for (int end = 0; end < 2; ++end) {
      try {
        (end == 0 ? start : goal).push_back(pool.addPose(o.type, end == 0 ? o.start : o.goal));
      } catch (const Error& e) {
        throw Error(e.kind(), file,
                    objectPath(i) + "." + kEnds[end] + " ('" + o.name + "'): " + e.reason());
      }
    }
  }
  instance.start = Arrangement(std::move(start));
  instance.goal = Arrangement(std::move(goal));
  return instance;
}

void Problem::save(const std::string& path, Links links) const {
  if (!scene || scene->source.empty())
    throw Error(ErrorKind::InvalidArgument, path,
                "the problem's scene was not loaded from a file, so the problem cannot name it");
  const fs::path directory = fs::absolute(fs::path(path)).lexically_normal().parent_path();
  nlohmann::json document;
  document["scene"] =
      fs::absolute(scene->source).lexically_normal().lexically_relative(directory).generic_string();
  nlohmann::json list = nlohmann::json::array();
  for (const ProblemObject& o : objects) {
    nlohmann::json item;
    item["name"] = o.name;
    item["type"] = scene->type(o.type).name;
    for (int end = 0; end < 2; ++end) {
      const Eigen::Isometry3d& X_WO = end == 0 ? o.start : o.goal;
      const Eigen::Vector3d p = X_WO.translation();
      item[kEnds[end]] = {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}, {"yaw", placementYaw(X_WO)}};
    }
    list.push_back(std::move(item));
  }
  document["objects"] = std::move(list);
  writeFileAtomically(path, jsonText(document, 2) + "\n", links);
}

}  // namespace rearrange::world
