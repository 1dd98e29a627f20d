// skin_follow.csv (skin_follow.hpp): per frame, the share of the fluid within one support of a character's skin.
#include "skin_follow.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "output.hpp"
#include "skin_shape.hpp"

namespace usph::host {

namespace {
constexpr const char* kHeader = "time,skin_set,followers,inside,within_support,share_within_support\n";
}

SkinFollow::SkinFollow(const SceneSpec& scene, const core::Simulation& sim, const std::filesystem::path& dir,
                       double resume_time)
    : dir_(dir) {
  for (const SetSpec& s : scene.sets)
    if (s.kinematic && s.kinematic->skin) {
      motion_ = std::make_shared<const SkinnedMotion>(s.shape, *s.kinematic, scene.dimensions);
      skin_set_ = s.name;
      break;
    }
  if (!motion_) return;
  for (const SetSpec& s : scene.sets) follower_set_.push_back(!s.boundary && !s.kinematic && !s.overlaps ? 1 : 0);
  follower_set_.resize(sim.sets().size(), 0);
  if (resume_time < 0.0) return;
  // A resumed run: the rows already written up to the checkpoint's time.
  std::ifstream in(file());
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line))
    if (!line.empty() && std::strtod(line.c_str(), nullptr) <= resume_time + 1e-9) rows_ += line + "\n";
}

SkinFollow::~SkinFollow() = default;

void SkinFollow::record(const core::Simulation& sim) {
  if (!motion_) return;
  const double t = sim.time(), H = sim.support();
  const auto tris = motion_->triangles(t);
  const core::ParticleStore& ps = sim.particles();
  const int32_t* set_of = ps.sets();
  struct Count {
    int64_t followers = 0, inside = 0, near = 0;
  };
  const Count c = tbb::parallel_reduce(
      tbb::blocked_range<int32_t>(0, ps.size(), 256), Count{},
      [&](const tbb::blocked_range<int32_t>& r, Count acc) {
        for (int32_t i = r.begin(); i < r.end(); ++i) {
          if (!follower_set_[size_t(set_of[i])]) continue;
          const Point3 x{ps.x(0)[i], ps.x(1)[i], ps.x(2)[i]};
          const bool in = winding_number(tris, x) > 0.5;
          ++acc.followers;
          acc.inside += in ? 1 : 0;
          acc.near += in || distance_to_triangles(tris, x) <= H ? 1 : 0;
        }
        return acc;
      },
      [](Count a, const Count& b) {
        a.followers += b.followers, a.inside += b.inside, a.near += b.near;
        return a;
      });
  char row[256];
  std::snprintf(row, sizeof row, "%.9g,%s,%lld,%lld,%lld,%.6f\n", t, skin_set_.c_str(), (long long)c.followers,
                (long long)c.inside, (long long)c.near, c.followers ? double(c.near) / double(c.followers) : 0.0);
  rows_ += row;
  write_file_atomically(file(), kHeader + rows_);
}

std::string SkinFollow::summary() const {
  std::istringstream in(rows_);
  std::string line;
  double sum = 0.0, low = 1.0;
  int n = 0;
  while (std::getline(in, line)) {
    const double share = std::strtod(line.c_str() + line.rfind(',') + 1, nullptr);
    sum += share, low = std::min(low, share), ++n;
  }
  char out[256];
  std::snprintf(out, sizeof out, "usph: %s: fluid within one support of the skin of '%s': mean %.1f %%, lowest %.1f %% over %d frames",
                file().string().c_str(), skin_set_.c_str(), n ? 100.0 * sum / n : 0.0, 100.0 * low, n);
  return out;
}

}  // namespace usph::host
