#pragma once
/// @file
/// RoadmapCache: the arm environment on disk (docs/architecture.md, "Performance model and
/// caching"). Two files per environment in a cache directory, both named by the environment key:
///   `<key>.roadmap`  the pose pool, the grasp configurations and the roadmap graph (ArmRoadmap);
///   `<key>.labels`   edge labels computed so far (ArmLabels records), saved on request;
/// and, for poses added to an environment (a problem's own), `<key>.added` under the key of the
/// environment and those poses (labelsKey()): their labels alone.
/// The key hashes the contents of the scene file, the planning file, the URDF and every mesh
/// they use, the arm::ArmWorldOptions, every ArmRoadmapOptions field that changes the result
/// (not `threads`) and the file format version: any change gives another key, hence a rebuild.
///
/// Each file starts with a 48-byte header: magic (8 bytes, "RRARMMAP", "RRARMLBL" or "RRARMAD2"),
/// format version (u32), reserved (u32), key (u64), payload length (u64), payload checksum (FNV-1a
/// 64, u64) and a checksum of the header's first 40 bytes (u64); numbers in the machine's byte
/// order (little-endian on the supported platforms). A file whose magic, version, key, length or
/// checksums do not match, or whose payload does not decode into an environment of this scene,
/// is reported through the log and ignored (the caller rebuilds): it is never trusted. Files are
/// written to a temporary name and renamed, so concurrent runs never read half a file.
///
/// The checks guard against damage, not forgery: a file that passes them is used as it is. So a
/// cache directory owned by another user, or that others (group or world) can write into, is
/// not used at all (one warning per directory; ssh's rule for ~/.ssh), and the directory is made
/// for its user alone (mode 0700). A symbolic link in place of a cache file is neither read nor
/// written through: it is reported like a damaged file and replaced, not its target
/// (Links::NoFollow of core/file_io.hpp).
///
/// The cache is an optimisation: when a file cannot be written (the directory cannot be created,
/// is not writable, the disk is full) the save is skipped with one warning per process through
/// the log, and the caller goes on with what it built. Temporary files of writers killed before
/// their rename are removed by the next save into the directory once they are ten minutes old
/// (removeStaleTemporaries() of core/file_io.hpp).
///
/// The pose pool is not stored as such: loading regenerates it from the scene, keeping exactly
/// the cached poses, and checks that it matches the file pose by pose.

#include <cstdint>
#include <memory>
#include <string>

#include "rearrange/arm/arm_labels.hpp"
#include "rearrange/arm/arm_roadmap.hpp"
#include "rearrange/arm/arm_world.hpp"

namespace rearrange::arm {

/// @brief The arm environment on disk: the `.roadmap` and `.labels` files of one environment key,
/// checked on read, written atomically.
class RoadmapCache {
 public:
  /// Version of both file formats (and of the algorithms that fill them).
  static constexpr std::uint32_t kFormatVersion = 5;

  /// A cache of the environment `key` in `directory` (created on the first save).
  /// `log` receives the reports of rejected files (the CLI prints them on stderr).
  RoadmapCache(std::string directory, std::uint64_t key, ProgressLog log = nullptr);

  /// $XDG_CACHE_HOME/rearrange, else $HOME/.cache/rearrange (each only when absolute), else
  /// ./.rearrange-cache.
  static std::string defaultDirectory();
  /// Why the cache does not use `directory` (see the file comment): it is owned by another user,
  /// others can write into it, or its path can never be made; empty if it is this user's alone
  /// or does not exist yet.
  static std::string distrust(const std::string& directory);
  /// The environment key of `armWorld` built with `options` (see the file comment).
  /// @throws Error(Io) if one of the files cannot be read.
  static std::uint64_t environmentKey(const arm::ArmWorld& armWorld,
                                      const ArmRoadmapOptions& options);

  /// The key of labels for an environment whose pool has poses beyond its own first `poses`
  /// (poses added to it, such as a benchmark's goals): `key` combined with their types and
  /// placements in order; `key` itself when there are none.
  static std::uint64_t labelsKey(std::uint64_t key, const world::PosePool& pool, PoseId poses);

  const std::string& directory() const { return directory_; }
  std::uint64_t key() const { return key_; }
  std::string roadmapPath() const;
  std::string labelsPath() const;

  /// The cached roadmap of `armWorld`, or null if there is none or it is rejected (reported;
  /// and, as the caller will build and save one, a directory it cannot be written into is
  /// warned about now, as saveRoadmap() would).
  std::unique_ptr<ArmRoadmap> loadRoadmap(const arm::ArmWorld& armWorld) const;
  /// Writes `roadmap` (atomically). Returns false (warned once through the log) if the directory
  /// cannot be created or the file cannot be written.
  bool saveRoadmap(const ArmRoadmap& roadmap) const;

  /// What loadLabels() does with an (edge, mode) `labels` has cached already.
  enum class Merge { Replace, MissingOnly };
  /// Loads the cached labels into `labels`, whose roadmap has `edges` edges and `poses` pool poses
  /// of its own (before any problem pose was added), replacing what it holds or (MissingOnly)
  /// adding only the entries it lacks. Returns the number of records loaded; 0 if there is no
  /// file or it is rejected (reported).
  std::size_t loadLabels(ArmLabels& labels, std::size_t edges, PoseId poses,
                         Merge merge = Merge::Replace) const;
  /// Writes the labels `labels` has cached for the roadmap's own `edges` and `poses`.
  /// Returns the number of records written: 0 (warned once through the log) if the directory
  /// cannot be created or the file cannot be written.
  std::size_t saveLabels(const ArmLabels& labels, std::size_t edges, PoseId poses) const;

  /// The file of labels of poses added to an environment (a problem's own poses), in a cache
  /// keyed by them (labelsKey()): `<key>.added`.
  std::string addedLabelsPath() const;
  /// Writes the labels of the poses [basePoses, poses) added to an environment of `baseEdges`
  /// edges and `basePoses` poses, which now has `edges` edges: for the base edges only the added
  /// poses' labels (every base edge's in a mode where all cover them, else those of the base
  /// edges the searches labelled), for the edges they brought everything (a 4-object tabletop
  /// problem: 5 MB, the environment's own file 23 MB).
  /// Returns the number of records written: 0 (warned once) if the file cannot be written.
  std::size_t saveAddedLabels(const ArmLabels& labels, std::size_t baseEdges, PoseId basePoses,
                              std::size_t edges, PoseId poses) const;
  /// Loads what saveAddedLabels() wrote into `labels`, whose base entries cover [0, basePoses)
  /// (the environment's own labels, loaded first); an entry covering more than those is left as
  /// it is, and with MissingOnly so is any cached edge the poses brought. Returns the number of
  /// (edge, mode) entries extended or loaded; 0 if there is no file or it is rejected (reported).
  std::size_t loadAddedLabels(ArmLabels& labels, std::size_t baseEdges, PoseId basePoses,
                              std::size_t edges, PoseId poses, Merge merge = Merge::Replace) const;

 private:
  /// The payload of the file at `path` if its header is valid for `magic`, else empty (reported).
  bool readPayload(const std::string& path, const char* magic, std::string& payload) const;
  /// False (warned once per directory, reason and process) if distrust() gives a reason.
  bool trusted() const;
  /// False, warning once per process that `path` cannot be written and `why`.
  bool unsaved(const std::string& path, const std::string& why) const;
  /// False (warned once per process) if the file cannot be written.
  bool writeFile(const std::string& path, const char* magic, const std::string& payload) const;
  void report(const std::string& line) const;
  /// report(), once per process for each line.
  void reportOnce(const std::string& line) const;
  /// Reports a cache file that does not decode, and what happens instead.
  void reject(const std::string& path, const std::string& why, const char* instead) const;

  std::string directory_;
  std::uint64_t key_;
  ProgressLog log_;
};

}  // namespace rearrange::arm
