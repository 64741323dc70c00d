#pragma once
// On-disk roadmap cache. Layout (little-endian, native doubles):
//   char magic[8] "DCRMAP\0\1" | u32 format version | u32 reserved (0)
//   u64 scene content hash | u64 build-parameter hash | u64 payload bytes | u64 payload FNV-1a
//   payload: u32 sphere count n | n x (x, y, z, radius) doubles
// Portals and edges are derived again on load: they are cheap and cannot then disagree with
// the spheres. Visibility is not stored (version 1 held the n x n matrix): a row is traced
// when a plan first needs it, in milliseconds, so a version 1 file is refused and rebuilt. Anything that does not match is rejected with Error(BadFormat), never trusted.
#include <string>

#include "roadmap/roadmap.hpp"

namespace dronecine::roadmap {

constexpr uint32_t kCacheVersion = 2;

void save_roadmap(const Roadmap& map, const std::string& path);
// Throws Error(Io) if the file cannot be read and Error(BadFormat) with the reason when it is
// corrupt, of another version, or built for another scene hash or other parameters.
// rays is the scene's static BVH (Scene::static_rays), for the visibility rows.
Roadmap load_roadmap(const std::string& path, uint64_t scene_hash, const BuildParams& params,
                     const geometry::Aabb& bounds, std::shared_ptr<const scene::RayScene> rays);

enum class CacheOutcome : int { NotUsed = 0, Loaded = 1, BuiltAndSaved = 2, RejectedAndRebuilt = 3 };

struct CachedBuild {
  Roadmap map;
  CacheOutcome outcome = CacheOutcome::NotUsed;
  std::string message;  // one sentence on what happened to the cache
};

// Loads the cache at path if it is valid for this scene and these parameters; otherwise
// builds (progress and cancellation as build_roadmap) and writes the cache. An empty path
// means no cache.
CachedBuild load_or_build(const scene::Scene& scene, const BuildParams& params, const std::string& path,
                          const ProgressFn& progress);

}  // namespace dronecine::roadmap
