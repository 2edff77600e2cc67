// The label cache of RoadmapCache (arm/roadmap_cache.hpp): the environment's labels file and
// the added poses' file; the files' common layout and checks are roadmap_cache.cpp's.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cache_format.hpp"
#include "rearrange/arm/roadmap_cache.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::arm {

using namespace cache_format;
namespace fs = std::filesystem;

namespace {

void putMode(Writer& w, const roadmap::LabelMode& mode) {
  w.put<std::uint8_t>(static_cast<std::uint8_t>(mode.kind));
  w.put<TypeId>(mode.heldType);
  w.put<GraspId>(mode.grasp);
}

/// The bytes of a label record before its poses: edge, mode (kind, type, grasp), blocked flag,
/// swept region, pose count.
constexpr std::size_t kRecordSize =
    3 * sizeof(std::int32_t) + 2 + 6 * sizeof(double) + sizeof(std::uint64_t);

void putRecords(Writer& w, const std::vector<LabelRecord>& records) {
  std::size_t bytes = sizeof(std::uint64_t);
  for (const LabelRecord& rec : records) bytes += kRecordSize + rec.poses.size() * sizeof(PoseId);
  w.reserve(bytes);
  w.put<std::uint64_t>(records.size());
  for (const LabelRecord& rec : records) {
    w.put<EdgeId>(rec.edge);
    putMode(w, rec.mode);
    w.put<std::uint8_t>(rec.blocked ? 1 : 0);
    for (int i = 0; i < 3; ++i) w.put<double>(rec.swept.min[i]);
    for (int i = 0; i < 3; ++i) w.put<double>(rec.swept.max[i]);
    w.put<std::uint64_t>(rec.poses.size());
    w.putAll(rec.poses);
  }
}

roadmap::LabelMode getMode(Reader& r, const std::vector<roadmap::LabelMode>& modes) {
  const auto kind = r.get<std::uint8_t>();
  const auto type = r.get<TypeId>();
  const auto grasp = r.get<GraspId>();
  const roadmap::LabelMode mode =
      kind == 0 ? roadmap::LabelMode::transit() : roadmap::LabelMode::transfer(type, grasp);
  if (kind > 1 || std::find(modes.begin(), modes.end(), mode) == modes.end())
    throw Corrupt{"an unknown label mode"};
  return mode;
}

/// Records of edges [edgeBegin, edgeEnd) in `modes` with labels among poses [poseBegin, poseEnd).
std::vector<LabelRecord> getRecords(Reader& r, const std::vector<roadmap::LabelMode>& modes,
                                    std::size_t edgeBegin, std::size_t edgeEnd, PoseId poseBegin,
                                    PoseId poseEnd) {
  std::vector<LabelRecord> records(r.count(kRecordSize));
  for (LabelRecord& rec : records) {
    rec.edge = r.get<EdgeId>();
    rec.mode = getMode(r, modes);
    if (rec.edge < 0 || static_cast<std::size_t>(rec.edge) < edgeBegin ||
        static_cast<std::size_t>(rec.edge) >= edgeEnd)
      throw Corrupt{"a record is out of range"};
    rec.blocked = r.get<std::uint8_t>() != 0;
    for (int i = 0; i < 3; ++i) rec.swept.min[i] = r.get<double>();
    for (int i = 0; i < 3; ++i) rec.swept.max[i] = r.get<double>();
    if (rec.swept.min.array().isNaN().any() || rec.swept.max.array().isNaN().any())
      throw Corrupt{"a swept region is not a number"};
    rec.poses.resize(r.count(sizeof(PoseId)));
    PoseId previous = poseBegin - 1;
    for (PoseId& p : rec.poses) {
      p = r.get<PoseId>();
      if (p <= previous || p >= poseEnd) throw Corrupt{"labels out of range or out of order"};
      previous = p;
    }
  }
  return records;
}

}  // namespace

std::size_t RoadmapCache::saveLabels(const ArmLabels& labels, std::size_t edges,
                                     PoseId poses) const {
  const std::vector<LabelRecord> records = labels.records(0, edges, 0, poses);
  Writer w;
  w.put<std::uint64_t>(edges);
  w.put<PoseId>(poses);
  putRecords(w, records);
  return writeFile(labelsPath(), kLabelsMagic, w.bytes()) ? records.size() : 0;
}

std::size_t RoadmapCache::loadLabels(ArmLabels& labels, std::size_t edges, PoseId poses,
                                     Merge merge) const {
  std::string payload;
  if (!readPayload(labelsPath(), kLabelsMagic, payload)) return 0;
  try {
    Reader r(payload);
    if (r.get<std::uint64_t>() != edges || r.get<PoseId>() != poses)
      throw Corrupt{"labels of a roadmap of another size"};
    const std::vector<LabelRecord> records = getRecords(r, labels.modes(), 0, edges, 0, poses);
    if (!r.done()) throw Corrupt{"trailing bytes"};
    labels.load(records, poses, merge == Merge::MissingOnly);
    return records.size();
  } catch (const Corrupt& c) {
    reject(labelsPath(), c.why, "labels will be recomputed");
  } catch (const Error& e) {
    reject(labelsPath(), e.what(), "labels will be recomputed");
  }
  return 0;
}

std::string RoadmapCache::addedLabelsPath() const {
  return (fs::path(directory_) / (hex(key_) + ".added")).string();
}

std::size_t RoadmapCache::saveAddedLabels(const ArmLabels& labels, std::size_t baseEdges,
                                          PoseId basePoses, std::size_t edges, PoseId poses) const {
  // A mode in which every base edge covers the added poses lists only the edges with labels
  // among them (the others have none); a mode the searches labelled in part lists every base
  // edge that covers them, with labels or not.
  std::vector<roadmap::LabelMode> complete;
  for (const roadmap::LabelMode& mode : labels.modes())
    if (labels.covers(mode, baseEdges, poses)) complete.push_back(mode);
  std::vector<LabelRecord> added, partial;
  for (LabelRecord& rec : labels.records(0, baseEdges, basePoses, poses)) {
    if (std::find(complete.begin(), complete.end(), rec.mode) == complete.end())
      partial.push_back(std::move(rec));
    else if (!rec.poses.empty())
      added.push_back(std::move(rec));
  }
  const std::vector<LabelRecord> brought = labels.records(baseEdges, edges, 0, poses);
  Writer w;
  w.put<std::uint64_t>(baseEdges);
  w.put<PoseId>(basePoses);
  w.put<std::uint64_t>(edges);
  w.put<PoseId>(poses);
  w.put<std::uint64_t>(complete.size());
  for (const roadmap::LabelMode& mode : complete) putMode(w, mode);
  putRecords(w, added);
  putRecords(w, brought);
  putRecords(w, partial);
  return writeFile(addedLabelsPath(), kAddedMagic, w.bytes())
             ? added.size() + brought.size() + partial.size()
             : 0;
}

std::size_t RoadmapCache::loadAddedLabels(ArmLabels& labels, std::size_t baseEdges,
                                          PoseId basePoses, std::size_t edges, PoseId poses,
                                          Merge merge) const {
  std::string payload;
  if (!readPayload(addedLabelsPath(), kAddedMagic, payload)) return 0;
  try {
    Reader r(payload);
    if (r.get<std::uint64_t>() != baseEdges || r.get<PoseId>() != basePoses ||
        r.get<std::uint64_t>() != edges || r.get<PoseId>() != poses)
      throw Corrupt{"labels of a roadmap of another size"};
    const std::vector<roadmap::LabelMode> modes = labels.modes();
    std::vector<roadmap::LabelMode> complete(r.count(1 + 2 * sizeof(std::int32_t)));
    for (roadmap::LabelMode& mode : complete) mode = getMode(r, modes);
    const std::vector<LabelRecord> added = getRecords(r, complete, 0, baseEdges, basePoses, poses);
    const std::vector<LabelRecord> brought = getRecords(r, modes, baseEdges, edges, 0, poses);
    const std::vector<LabelRecord> partial = getRecords(r, modes, 0, baseEdges, basePoses, poses);
    if (!r.done()) throw Corrupt{"trailing bytes"};
    for (const LabelRecord& rec : partial)
      if (std::find(complete.begin(), complete.end(), rec.mode) != complete.end())
        throw Corrupt{"a record of a mode listed whole among those labelled in part"};
    // Every base edge of a complete mode covers the added poses: with the listed labels, or none.
    std::size_t extended = 0;
    std::vector<std::vector<PoseId>> more(baseEdges);
    for (const roadmap::LabelMode& mode : complete) {
      for (std::vector<PoseId>& m : more) m.clear();
      for (const LabelRecord& rec : added)
        if (rec.mode == mode) more[static_cast<std::size_t>(rec.edge)] = rec.poses;
      for (std::size_t e = 0; e < baseEdges; ++e)
        extended += labels.extend(static_cast<EdgeId>(e), mode, basePoses, more[e], poses) ? 1 : 0;
    }
    for (const LabelRecord& rec : partial)
      extended += labels.extend(rec.edge, rec.mode, basePoses, rec.poses, poses) ? 1 : 0;
    labels.load(brought, poses, merge == Merge::MissingOnly);
    return extended + brought.size();
  } catch (const Corrupt& c) {
    reject(addedLabelsPath(), c.why, "labels will be recomputed");
  } catch (const Error& e) {
    reject(addedLabelsPath(), e.what(), "labels will be recomputed");
  }
  return 0;
}

}  // namespace rearrange::arm
