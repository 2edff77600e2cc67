#include "rearrange/world/plan_io.hpp"

#include <cctype>
#include <filesystem>

#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/world/json_text.hpp"
#include "text.hpp"
#include "world/json_reader.hpp"

namespace rearrange::world {

namespace {

constexpr const char* kFormat = "rearrange-plan";
constexpr int kVersion = 1;
constexpr double kTransformTolerance = 1e-6;

const char* const kSegments[3] = {"transit_in", "transfer", "transit_out"};

JointPath& segment(Move& move, int s) {
  return s == 0 ? move.transitIn : s == 1 ? move.transfer : move.transitOut;
}
const JointPath& segment(const Move& move, int s) {
  return s == 0 ? move.transitIn : s == 1 ? move.transfer : move.transitOut;
}

std::string movePath(std::size_t i) { return "moves[" + std::to_string(i) + "]"; }

nlohmann::json placementJson(PoseId id, const Eigen::Isometry3d& X_WO) {
  const Eigen::Vector3d p = X_WO.translation();
  return {{"pose", id}, {"x", p.x()}, {"y", p.y()}, {"z", p.z()}, {"yaw", placementYaw(X_WO)}};
}

PoseId readPlacement(const JsonReader& r, Eigen::Isometry3d& X_WO) {
  r.allowOnly({"pose", "x", "y", "z", "yaw"});
  const auto id = static_cast<PoseId>(r.field("pose").integer(0, INT32_MAX));
  X_WO = makePlacement(r.field("x").number(), r.field("y").number(), r.field("z").number(),
                       r.field("yaw").number());
  return id;
}

}  // namespace

PlanFile makePlanFile(const Plan& plan, const Problem& problem, const PosePool& pool) {
  const auto bad = [](std::size_t i, const std::string& why) {
    throw Error(ErrorKind::InvalidArgument, "plan", movePath(i) + ": " + why);
  };
  PlanFile file;
  file.problemFile = std::filesystem::path(problem.source).filename().string();
  file.problemFingerprint = problem.fingerprint();
  file.plan = plan;
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Move& m = plan.moves[i];
    if (m.object < 0 || static_cast<std::size_t>(m.object) >= problem.objects.size())
      bad(i, "object " + std::to_string(m.object) + " is not an object of the problem");
    if (m.grasp < 0 || m.placeGrasp < 0) bad(i, "the move has no grasp at one of its ends");
    for (PoseId p : {m.from, m.to})
      if (p < 0 || static_cast<std::size_t>(p) >= pool.size())
        bad(i, "pose " + std::to_string(p) + " is not in the pose pool");
    file.records.push_back({problem.objects[static_cast<std::size_t>(m.object)].name,
                            pool.X_WO(m.from), pool.X_WO(m.to)});
  }
  return file;
}

void writePlan(const std::string& path, const Plan& plan, const Problem& problem,
               const PosePool& pool, Links links) {
  writePlan(path, makePlanFile(plan, problem, pool), links);
}

void writePlan(const std::string& path, const PlanFile& file, Links links) {
  const auto bad = [](std::size_t i, const std::string& why) {
    throw Error(ErrorKind::InvalidArgument, "plan", movePath(i) + ": " + why);
  };
  const Plan& plan = file.plan;
  if (file.records.size() != plan.moves.size())
    throw Error(ErrorKind::InvalidArgument, "plan",
                std::to_string(file.records.size()) + " move records for " +
                    std::to_string(plan.moves.size()) + " moves");
  // Written by hand around jsonText() so that each waypoint takes one line.
  const nlohmann::json header = {{"file", file.problemFile},
                                 {"fingerprint", file.problemFingerprint}};
  std::string text = "{\n  \"format\": \"" + std::string(kFormat) +
                     "\",\n  \"version\": " + std::to_string(kVersion) +
                     ",\n  \"problem\": " + jsonText(header) + ",\n  \"moves\": [";
  Eigen::Index dimension = -1;
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Move& m = plan.moves[i];
    const PlanFile::MoveRecord& record = file.records[i];
    const nlohmann::json fields = {{"object", m.object},
                                   {"object_name", record.objectName},
                                   {"grasp", m.grasp},
                                   {"place_grasp", m.placeGrasp},
                                   {"from", placementJson(m.from, record.X_WFrom)},
                                   {"to", placementJson(m.to, record.X_WTo)}};
    std::string move = jsonText(fields);
    move.pop_back();  // the closing brace: the segments follow
    for (int s = 0; s < 3; ++s) {
      move += ",\n     \"" + std::string(kSegments[s]) + "\": [";
      const JointPath& waypoints = segment(m, s);
      for (std::size_t w = 0; w < waypoints.size(); ++w) {
        const Eigen::VectorXd& q = waypoints[w];
        if (dimension < 0) dimension = q.size();
        if (q.size() != dimension || !q.allFinite())
          bad(i, std::string(kSegments[s]) + ": every waypoint must be finite and of dimension " +
                     std::to_string(dimension));
        move += (w == 0 ? "\n       " : ",\n       ") +
                jsonText(nlohmann::json(std::vector<double>(q.data(), q.data() + q.size())));
      }
      move += "]";
    }
    text += (i == 0 ? "\n    " : ",\n    ") + move + "}";
  }
  text += "\n  ]\n}\n";
  writeFileAtomically(path, text, links);
}

PlanFile readPlan(const std::string& path) { return parsePlan(readTextFile(path), path); }

PlanFile parsePlan(const std::string& text, const std::string& path) {
  const nlohmann::json document = parseJson(text, path);
  const JsonReader root(document, path);
  root.allowOnly({"format", "version", "problem", "moves"});
  const JsonReader format = root.field("format");
  if (format.string() != kFormat)
    format.fail(ErrorKind::Schema, "expected \"" + std::string(kFormat) + "\" (not a plan file?)");
  root.field("version").integer(kVersion, kVersion);

  PlanFile file;
  file.source = path;
  const JsonReader header = root.field("problem");
  header.allowOnly({"file", "fingerprint"});
  if (header.has("file")) file.problemFile = header.field("file").string();
  // Hexadecimal digits in either case name one value: lower case, as Problem::fingerprint()
  // writes them, so every comparison of a plan with its problem agrees ("FB3F..." was "another
  // problem").
  file.problemFingerprint = header.field("fingerprint").string();
  for (char& c : file.problemFingerprint)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));

  Eigen::Index dimension = -1;
  for (const JsonReader& item : root.field("moves").elements()) {
    item.allowOnly({"object", "object_name", "grasp", "place_grasp", "from", "to", "transit_in",
                    "transfer", "transit_out"});
    Move move;
    PlanFile::MoveRecord record;
    move.object = static_cast<ObjectId>(item.field("object").integer(0, INT32_MAX));
    record.objectName = item.field("object_name").string();
    move.grasp = static_cast<GraspId>(item.field("grasp").integer(0, INT32_MAX));
    move.placeGrasp = move.grasp;  // a plan without regrasps may omit it
    if (item.has("place_grasp"))
      move.placeGrasp = static_cast<GraspId>(item.field("place_grasp").integer(0, INT32_MAX));
    move.from = readPlacement(item.field("from"), record.X_WFrom);
    move.to = readPlacement(item.field("to"), record.X_WTo);
    for (int s = 0; s < 3; ++s) {
      JointPath& waypoints = segment(move, s);
      for (const JsonReader& q : item.field(kSegments[s]).elements()) {
        waypoints.push_back(q.numbers(dimension < 0 ? 0 : static_cast<std::size_t>(dimension)));
        if (waypoints.back().size() == 0) q.fail(ErrorKind::Schema, "a waypoint is empty");
        dimension = waypoints.back().size();
      }
    }
    file.plan.moves.push_back(std::move(move));
    file.records.push_back(std::move(record));
  }
  return file;
}

void checkPlanFingerprint(const PlanFile& file, const Problem& problem) {
  const std::string fingerprint = problem.fingerprint();
  if (file.problemFingerprint != fingerprint)
    throw Error(ErrorKind::Mismatch, file.source,
                "the plan is for another problem: its fingerprint is '" +
                    file.problemFingerprint + "' (problem '" + file.problemFile +
                    "'), the problem's is '" + fingerprint + "'");
}

void checkPlanMatches(const PlanFile& file, const Problem& problem, const PosePool& pool) {
  const auto mismatch = [&](const std::string& why) {
    throw Error(ErrorKind::Mismatch, file.source, why);
  };
  checkPlanFingerprint(file, problem);
  for (std::size_t i = 0; i < file.plan.moves.size(); ++i) {
    const Move& m = file.plan.moves[i];
    const PlanFile::MoveRecord& r = file.records[i];
    if (static_cast<std::size_t>(m.object) >= problem.objects.size())
      mismatch(movePath(i) + ": object " + std::to_string(m.object) + " is not in the problem");
    const ProblemObject& o = problem.objects[static_cast<std::size_t>(m.object)];
    if (o.name != r.objectName)
      mismatch(movePath(i) + ": object " + std::to_string(m.object) + " is '" + o.name +
               "' in the problem, '" + r.objectName + "' in the plan");
    for (int end = 0; end < 2; ++end) {
      const PoseId id = end == 0 ? m.from : m.to;
      const Eigen::Isometry3d& recorded = end == 0 ? r.X_WFrom : r.X_WTo;
      const std::string what =
          movePath(i) + "." + (end == 0 ? "from" : "to") + ": pose " + std::to_string(id);
      if (static_cast<std::size_t>(id) >= pool.size())
        mismatch(what + " is not in the pose pool (" + std::to_string(pool.size()) + " poses)");
      if (pool.type(id) != o.type)
        mismatch(what + " is for type '" + pool.scene().type(pool.type(id)).name + "', object '" +
                 o.name + "' is a '" + pool.scene().type(o.type).name + "'");
      if ((pool.X_WO(id).matrix() - recorded.matrix()).cwiseAbs().maxCoeff() > kTransformTolerance)
        mismatch(what + " is at " + formatPosition(pool.X_WO(id).translation()) +
                 " in the pool, at " + formatPosition(recorded.translation()) + " in the plan");
    }
  }
}

}  // namespace rearrange::world
