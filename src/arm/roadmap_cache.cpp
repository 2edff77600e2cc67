#include "rearrange/arm/roadmap_cache.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <set>
#include <sstream>
#include <type_traits>

#include "cache_format.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/file_io.hpp"
#include "rearrange/core/fnv_hash.hpp"

namespace rearrange::arm {

using namespace cache_format;

namespace {

namespace fs = std::filesystem;

/// The graph of vertices (kinds, poses, grasps, configurations) and edges read from the cache,
/// rebuilt with the LabeledGraph API in an order that gives every vertex and edge its cached id:
/// edges in id order, each preceded by the vertices it needs; a grasp vertex and its pre-grasp
/// are added together with their approach edge (LabeledGraph::addGrasp()).
struct GraphRecord {
  int dimension = 0;
  std::vector<roadmap::VertexKind> kinds;
  std::vector<PoseId> poses;
  std::vector<GraspId> grasps;
  std::vector<Eigen::VectorXd> configurations;
  std::vector<std::pair<VertexId, VertexId>> edges;

  void replay(roadmap::LabeledGraph& graph) const {
    const auto vertexCount = static_cast<VertexId>(kinds.size());
    VertexId next = 0;
    auto addUpTo = [&](VertexId last) {
      for (; next <= last; ++next) {
        switch (kinds[next]) {
          case roadmap::VertexKind::Roadmap:
            graph.addVertex(configurations[next]);
            break;
          case roadmap::VertexKind::Home:
            graph.setHome(configurations[next]);
            break;
          default:
            throw Corrupt{"a grasp vertex is used before its approach edge"};
        }
      }
    };
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto [a, b] = edges[e];
      if (a < 0 || b < 0 || a >= vertexCount || b >= vertexCount || a == b)
        throw Corrupt{"an edge is out of range"};
      const bool approach = kinds[b] == roadmap::VertexKind::Grasp && a == b + 1 &&
                            kinds[a] == roadmap::VertexKind::PreGrasp && b >= next &&
                            poses[a] == poses[b] && grasps[a] == grasps[b];
      if (approach) {
        addUpTo(b - 1);
        const roadmap::GraspVertices g =
            graph.addGrasp(poses[b], grasps[b], configurations[b], configurations[a]);
        next = a + 1;
        if (g.vertex != b || g.approach != static_cast<EdgeId>(e))
          throw Corrupt{"an approach edge is out of order"};
      } else {
        addUpTo(std::max(a, b));
        if (graph.addEdge(a, b) != static_cast<EdgeId>(e)) throw Corrupt{"an edge is repeated"};
      }
    }
    addUpTo(vertexCount - 1);
    graph.finalize();
  }
};

/// One pose of the payload: type, position, yaw and support region.
struct PoseRecord {
  TypeId type = kInvalidId;
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
  std::int32_t region = -1;

  static constexpr std::size_t kBytes = 2 * sizeof(std::int32_t) + 4 * sizeof(double);
  void write(Writer& w) const {
    w.put(type);
    for (double v : {x, y, z, yaw}) w.put(v);
    w.put(region);
  }
  static PoseRecord read(Reader& r) {
    PoseRecord p;
    p.type = r.get<TypeId>();
    p.x = r.get<double>();
    p.y = r.get<double>();
    p.z = r.get<double>();
    p.yaw = r.get<double>();
    p.region = r.get<std::int32_t>();
    return p;
  }
};

}  // namespace

RoadmapCache::RoadmapCache(std::string directory, std::uint64_t key, ProgressLog log)
    : directory_(std::move(directory)), key_(key), log_(std::move(log)) {}

std::string RoadmapCache::defaultDirectory() {
  // Relative values are ignored, as the XDG base-directory specification says: they would
  // name a folder of whatever the working directory is.
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && fs::path(xdg).is_absolute())
    return (fs::path(xdg) / "rearrange").string();
  if (const char* home = std::getenv("HOME"); home && fs::path(home).is_absolute())
    return (fs::path(home) / ".cache" / "rearrange").string();
  return ".rearrange-cache";
}

std::uint64_t RoadmapCache::environmentKey(const arm::ArmWorld& armWorld,
                                           const ArmRoadmapOptions& options) {
  Fnv1a h;
  h.str("rearrange arm environment").u64(kFormatVersion);
  // Files by content, in a fixed order; each mesh once.
  std::set<std::string> meshes;
  for (const world::StaticObstacle& o : armWorld.scene().obstacles)
    if (!o.meshFile.empty()) meshes.insert(o.meshFile);
  for (const world::ObjectType& t : armWorld.scene().types)
    if (!t.meshFile.empty()) meshes.insert(t.meshFile);
  for (const robot::Link& link : armWorld.model().links())
    for (const geometry::PlacedShape& s : link.collision)
      if (s.shape.mesh && !s.shape.mesh->source.empty()) meshes.insert(s.shape.mesh->source);
  h.str(readTextFile(armWorld.scene().source));
  h.str(readTextFile(armWorld.planningFile()));
  h.str(readTextFile(armWorld.model().source()));
  for (const std::string& m : meshes) h.str(readTextFile(m));
  // Parameters.
  h.f64(armWorld.options().margin).f64(armWorld.options().resolution);
  h.u64(static_cast<std::uint64_t>(options.vertices))
      .u64(static_cast<std::uint64_t>(options.neighbors));
  h.f64(options.graspBias)
      .f64(options.biasSigma)
      .u64(static_cast<std::uint64_t>(options.ikAttempts));
  h.u64(options.seed).f64(options.approachLift).f64(kMaxApproachJump).u64(kApproachRefinement);
  h.f64(kGraspSeedSpacing)
      .u64(static_cast<std::uint64_t>(kGraspIkSolutions))
      .f64(kGraspLimitMargin);
  h.u64(static_cast<std::uint64_t>(options.retreatSteps))
      .f64(options.retreatStep)
      .f64(options.retreatLift);
  return h.value();
}

std::uint64_t RoadmapCache::labelsKey(std::uint64_t key, const world::PosePool& pool,
                                      PoseId poses) {
  if (static_cast<std::size_t>(poses) >= pool.size()) return key;
  Fnv1a h;
  h.u64(key).str("added poses");
  for (PoseId p = poses; p < static_cast<PoseId>(pool.size()); ++p) {
    const Eigen::Vector3d t = pool.X_WO(p).translation();
    h.u64(static_cast<std::uint64_t>(pool.type(p))).f64(t.x()).f64(t.y()).f64(t.z());
    h.f64(world::placementYaw(pool.X_WO(p)));
  }
  return h.value();
}

std::string RoadmapCache::roadmapPath() const {
  return (fs::path(directory_) / (hex(key_) + ".roadmap")).string();
}
std::string RoadmapCache::labelsPath() const {
  return (fs::path(directory_) / (hex(key_) + ".labels")).string();
}

void RoadmapCache::report(const std::string& line) const {
  if (log_) log_(line);
}

void RoadmapCache::reportOnce(const std::string& line) const {
  // A file or directory read twice in one run (the roadmap's labels by two loads) was reported
  // twice.
  static std::mutex mutex;
  static std::set<std::string> said;
  const std::lock_guard<std::mutex> lock(mutex);
  if (said.insert(line).second) report(line);
}

void RoadmapCache::reject(const std::string& path, const std::string& why,
                          const char* instead) const {
  reportOnce("cache: rejecting " + path + " (" + why + "); " + instead);
}

std::string RoadmapCache::distrust(const std::string& directory) {
  struct stat st {};
  try {
    // A path that can never be made (a dangling link, a file on the way) is said before the
    // build rather than when its result is saved.
    checkDirectoryPath(directory);
  } catch (const Error& e) {
    return e.reason();
  }
  const auto octal = [](mode_t mode) {
    std::ostringstream text;
    text << std::oct << std::setw(4) << std::setfill('0') << (mode & 07777);
    return text.str();
  };
  // Every folder above it, links resolved, as ssh checks those above ~/.ssh: one that another
  // user than root owns, or that group or others can write into and is not sticky (as /tmp is),
  // lets them rename the cache directory away and put one of their own in its place.
  std::error_code ec;
  const fs::path absolute = fs::absolute(directory, ec);
  const fs::path resolved = ec ? fs::path() : fs::weakly_canonical(absolute, ec);
  if (!ec && !resolved.empty())
    for (fs::path above = resolved.parent_path();; above = above.parent_path()) {
      struct stat up {};
      if (::stat(above.c_str(), &up) == 0) {
        if (up.st_uid != 0 && up.st_uid != ::geteuid())
          return "the folder '" + above.string() + "' above it is owned by another user (uid " +
                 std::to_string(up.st_uid) + ")";
        if ((up.st_mode & (S_IWGRP | S_IWOTH)) != 0 && (up.st_mode & S_ISVTX) == 0)
          return "others can write into the folder '" + above.string() +
                 "' above it, which is not sticky (mode " + octal(up.st_mode) +
                 "; chmod go-w or +t to use it)";
      }
      if (above == above.parent_path()) break;
    }
  // A directory that does not exist yet is made by the first save, for this user alone.
  if (::stat(directory.c_str(), &st) != 0) return "";
  if (st.st_uid != ::geteuid())
    return "it is owned by another user (uid " + std::to_string(st.st_uid) + ")";
  if ((st.st_mode & (S_IWGRP | S_IWOTH)) != 0)
    return "others can write into it (mode " + octal(st.st_mode) + "; chmod go-w to use it)";
  return "";
}

bool RoadmapCache::trusted() const {
  const std::string why = distrust(directory_);
  if (why.empty()) return true;
  reportOnce("warning: cache: not using " + directory_ + ": " + why +
             "; environments are built afresh and not saved");
  return false;
}

bool RoadmapCache::readPayload(const std::string& path, const char* magic,
                               std::string& payload) const {
  std::error_code ec;
  if (!trusted() || !fs::exists(fs::symlink_status(path, ec))) return false;
  std::string bytes;
  try {
    bytes = readTextFile(path, Links::NoFollow);
  } catch (const Error& e) {
    reportOnce(std::string("cache: cannot read ") + e.what() + "; rebuilding");
    return false;
  }
  auto rejected = [&](const std::string& why) {
    reject(path, why, "rebuilding");
    return false;
  };
  if (bytes.size() < kHeaderSize) return rejected("shorter than its header");
  // A magic that differs in its last byte alone is another format of this kind (RRARMADD
  // before RRARMAD2), written by an older binary or a newer one.
  if (std::memcmp(bytes.data(), magic, 7) == 0 && bytes[7] != magic[7])
    return rejected("written in another format of this kind");
  if (std::memcmp(bytes.data(), magic, 8) != 0) return rejected("not a cache file of this kind");
  std::uint32_t version;
  std::uint64_t key, length, checksum, headerChecksum;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&key, bytes.data() + 16, 8);
  std::memcpy(&length, bytes.data() + 24, 8);
  std::memcpy(&checksum, bytes.data() + 32, 8);
  std::memcpy(&headerChecksum, bytes.data() + 40, 8);
  if (Fnv1a().bytes(bytes.data(), 40).value() != headerChecksum)
    return rejected("header checksum mismatch");
  if (version != kFormatVersion) return rejected("format version " + std::to_string(version));
  if (key != key_) return rejected("written for another environment key");
  if (length != bytes.size() - kHeaderSize) return rejected("truncated or padded payload");
  if (Fnv1a().bytes(bytes.data() + kHeaderSize, length).value() != checksum)
    return rejected("payload checksum mismatch");
  payload = bytes.substr(kHeaderSize);
  return true;
}

bool RoadmapCache::unsaved(const std::string& path, const std::string& why) const {
  // The cache is an optimisation: a directory that cannot be created or written, or a full
  // disk, costs the next run a rebuild, not this run its result. One warning per process.
  static std::atomic<bool> warned{false};
  if (!warned.exchange(true))
    report("warning: cache: cannot write " + path + " (" + why +
           "); going on without saving the environment");
  return false;
}

bool RoadmapCache::writeFile(const std::string& path, const char* magic,
                             const std::string& payload) const {
  const auto skip = [&](const std::string& why) { return unsaved(path, why); };
  // Checked before creating (a path that can never be made is said once, not as a failed
  // write) and after (a directory another user made meanwhile is not written into).
  if (!trusted()) return false;
  std::error_code ec;
  if (fs::create_directories(directory_, ec)) fs::permissions(directory_, fs::perms::owner_all, ec);
  if (ec) return skip("cannot create the cache directory: " + ec.message());
  if (!trusted()) return false;
  // Writers killed before their rename leave temporary files: reclaimed here, on the next write.
  removeStaleTemporaries(directory_);
  std::string header(kHeaderSize, '\0');
  std::memcpy(header.data(), magic, 8);
  const std::uint32_t version = kFormatVersion;
  const std::uint64_t length = payload.size();
  const std::uint64_t checksum = Fnv1a().bytes(payload.data(), payload.size()).value();
  std::memcpy(header.data() + 8, &version, 4);
  std::memcpy(header.data() + 16, &key_, 8);
  std::memcpy(header.data() + 24, &length, 8);
  std::memcpy(header.data() + 32, &checksum, 8);
  // A file larger than any input may be could not be read back: every run would redo its work.
  if (header.size() + payload.size() > kMaxInputFileBytes)
    return skip("it would take " + std::to_string(header.size() + payload.size()) +
                " bytes, more than the " + std::to_string(kMaxInputFileBytes / (1024 * 1024)) +
                " MiB an input file may have (too many objects or vertices for the cache)");
  const std::uint64_t headerChecksum = Fnv1a().bytes(header.data(), 40).value();
  std::memcpy(header.data() + 40, &headerChecksum, 8);
  try {
    writeFileAtomically(path, header + payload, Links::NoFollow);
  } catch (const Error& e) {
    return skip(e.reason());
  }
  return true;
}

bool RoadmapCache::saveRoadmap(const ArmRoadmap& roadmap) const {
  Writer w;
  const world::PosePool& pool = roadmap.pool;
  const roadmap::LabeledGraph& graph = roadmap.graph;
  w.put<std::uint64_t>(pool.size());
  for (PoseId p = 0; p < static_cast<PoseId>(pool.size()); ++p) {
    const Eigen::Vector3d t = pool.X_WO(p).translation();
    PoseRecord{pool.type(p), t.x(), t.y(), t.z(), world::placementYaw(pool.X_WO(p)), pool.region(p)}
        .write(w);
  }
  w.put<std::uint32_t>(static_cast<std::uint32_t>(graph.dimension()));
  for (PoseId p = 0; p < static_cast<PoseId>(pool.size()); ++p) {
    const auto& configs = roadmap.grasps[static_cast<std::size_t>(p)];
    w.put<std::uint64_t>(configs.size());
    for (const GraspConfiguration& g : configs) {
      w.put<GraspId>(g.grasp);
      w.vector(g.q);
      w.vector(g.preGrasp);
    }
  }
  w.put<std::uint64_t>(graph.vertexCount());
  for (VertexId v = 0; v < static_cast<VertexId>(graph.vertexCount()); ++v) {
    w.put<std::uint8_t>(static_cast<std::uint8_t>(graph.kind(v)));
    w.put<PoseId>(graph.vertexPose(v));
    w.put<GraspId>(graph.vertexGrasp(v));
    w.vector(graph.configuration(v));
  }
  w.put<std::uint64_t>(graph.edgeCount());
  for (EdgeId e = 0; e < static_cast<EdgeId>(graph.edgeCount()); ++e) {
    w.put<VertexId>(graph.edgeSource(e));
    w.put<VertexId>(graph.edgeTarget(e));
  }
  const ArmRoadmapStats& s = roadmap.stats;
  w.put<std::uint64_t>(s.candidatePoses);
  w.put<std::uint64_t>(s.roadmapVertices);
  w.put<std::uint64_t>(s.retreatVertices);
  w.put<std::uint64_t>(s.sampleAttempts);
  w.put<double>(s.poolSeconds);
  w.put<double>(s.roadmapSeconds);
  return writeFile(roadmapPath(), kRoadmapMagic, w.bytes());
}

std::unique_ptr<ArmRoadmap> RoadmapCache::loadRoadmap(const arm::ArmWorld& armWorld) const {
  // Without a roadmap here the caller builds one (minutes) and saves it: a directory it cannot
  // be saved into is said now, not once it is built.
  const auto none = [&] {
    try {
      if (trusted()) checkOutputDirectory(directory_);
    } catch (const Error& e) {
      unsaved(roadmapPath(), e.reason());
    }
    return std::unique_ptr<ArmRoadmap>();
  };
  std::string payload;
  if (!readPayload(roadmapPath(), kRoadmapMagic, payload)) return none();
  try {
    Reader r(payload);
    const int dof = armWorld.group().dof();
    auto roadmap = std::make_unique<ArmRoadmap>(armWorld.scenePtr(), dof);
    const world::Scene& scene = armWorld.scene();

    // The pool: regenerated from the scene, keeping the cached poses.
    const std::uint64_t poseCount = r.count(PoseRecord::kBytes);
    std::vector<PoseRecord> poses(poseCount);
    world::PosePool cached(armWorld.scenePtr());
    for (PoseRecord& p : poses) {
      p = PoseRecord::read(r);
      if (p.type < 0 || static_cast<std::size_t>(p.type) >= scene.types.size())
        throw Corrupt{"a pose type is out of range"};
      cached.addPose(p.type, world::makePlacement(p.x, p.y, p.z, p.yaw));
    }
    roadmap->pool = world::PosePool::generate(armWorld.scenePtr(),
                                              [&](TypeId type, const Eigen::Isometry3d& X_WO) {
                                                return cached.findPose(type, X_WO) != kInvalidId;
                                              });
    const world::PosePool& pool = roadmap->pool;
    if (pool.size() != poseCount) throw Corrupt{"the scene's pose pool no longer matches"};
    for (PoseId p = 0; p < static_cast<PoseId>(poseCount); ++p) {
      const PoseRecord& want = poses[static_cast<std::size_t>(p)];
      const Eigen::Vector3d t = pool.X_WO(p).translation();
      if (pool.type(p) != want.type || pool.region(p) != want.region ||
          (t - Eigen::Vector3d(want.x, want.y, want.z)).norm() > 1e-9 ||
          std::abs(std::remainder(world::placementYaw(pool.X_WO(p)) - want.yaw, 2 * EIGEN_PI)) >
              1e-9)
        throw Corrupt{"pose " + std::to_string(p) + " differs from the scene's pose pool"};
    }

    if (r.get<std::uint32_t>() != static_cast<std::uint32_t>(dof))
      throw Corrupt{"configurations of another size"};
    // A grasp id indexes its type's grasp set wherever it is used: one out of range is a
    // corrupt file here, not a failed command later.
    const auto checkGrasp = [&](GraspId grasp, PoseId pose, const char* what) {
      if (grasp < 0 || static_cast<std::size_t>(grasp) >= armWorld.graspSet(pool.type(pose)).size())
        throw Corrupt{std::string(what) + " of pose " + std::to_string(pose) + " has grasp id " +
                      std::to_string(grasp) + ", out of its type's grasp set"};
    };
    roadmap->grasps.resize(poseCount);
    for (PoseId p = 0; p < static_cast<PoseId>(poseCount); ++p) {
      auto& configs = roadmap->grasps[static_cast<std::size_t>(p)];
      configs.resize(r.count(sizeof(GraspId) + 2 * sizeof(double) * dof));
      for (GraspConfiguration& g : configs) {
        g.grasp = r.get<GraspId>();
        checkGrasp(g.grasp, p, "a grasp configuration");
        g.q = r.vector(dof);
        g.preGrasp = r.vector(dof);
      }
    }

    GraphRecord graph;
    graph.dimension = dof;
    const std::uint64_t vertexCount = r.count(1 + 2 * sizeof(std::int32_t) + sizeof(double) * dof);
    for (std::uint64_t v = 0; v < vertexCount; ++v) {
      const auto kind = r.get<std::uint8_t>();
      if (kind > static_cast<std::uint8_t>(roadmap::VertexKind::Grasp))
        throw Corrupt{"an unknown vertex kind"};
      graph.kinds.push_back(static_cast<roadmap::VertexKind>(kind));
      graph.poses.push_back(r.get<PoseId>());
      graph.grasps.push_back(r.get<GraspId>());
      graph.configurations.push_back(r.vector(dof));
      if (graph.kinds.back() >= roadmap::VertexKind::PreGrasp &&
          (graph.poses.back() < 0 || static_cast<std::uint64_t>(graph.poses.back()) >= poseCount))
        throw Corrupt{"a grasp vertex of an unknown pose"};
      if (graph.kinds.back() >= roadmap::VertexKind::PreGrasp)
        checkGrasp(graph.grasps.back(), graph.poses.back(), "a grasp vertex");
    }
    const std::uint64_t edgeCount = r.count(2 * sizeof(VertexId));
    for (std::uint64_t e = 0; e < edgeCount; ++e) {
      const auto a = r.get<VertexId>();
      graph.edges.emplace_back(a, r.get<VertexId>());
    }
    graph.replay(roadmap->graph);

    ArmRoadmapStats& s = roadmap->stats;
    s.candidatePoses = r.get<std::uint64_t>();
    s.roadmapVertices = r.get<std::uint64_t>();
    s.retreatVertices = r.get<std::uint64_t>();
    s.sampleAttempts = r.get<std::uint64_t>();
    s.poolSeconds = r.get<double>();
    s.roadmapSeconds = r.get<double>();
    if (!r.done()) throw Corrupt{"trailing bytes"};
    return roadmap;
  } catch (const Corrupt& c) {
    reject(roadmapPath(), c.why, "rebuilding");
  } catch (const Error& e) {
    reject(roadmapPath(), e.what(), "rebuilding");
  }
  return none();
}

}  // namespace rearrange::arm
