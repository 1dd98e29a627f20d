#include "release_delay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace usph::host {

double front_at(const FrontTrack& track, double T) {
  for (size_t k = 1; k < track.size(); ++k)
    if (track[k - 1].first <= T && T <= track[k].first) {
      const auto& [T0, Z0] = track[k - 1];
      const auto& [T1, Z1] = track[k];
      return Z0 + (Z1 - Z0) * (T - T0) / std::max(T1 - T0, 1e-12);
    }
  return std::nan("");
}

FrontErrors front_errors(const FrontTrack& track, const FrontTrack& reference, double t_max, double dT) {
  FrontErrors e;
  for (const auto& [T, Z] : reference) {
    if (T > t_max + 1e-12) break;
    const double rel = std::abs(front_at(track, T - dT) - Z) / Z;
    if (!std::isfinite(rel)) continue;
    e.mean += rel;
    e.worst = std::max(e.worst, rel);
    ++e.points;
  }
  if (e.points) e.mean /= e.points;
  return e;
}

ReleaseDelayFit fit_release_delay(const FrontTrack& track, const FrontTrack& reference, double t_max, double lo,
                                  double hi) {
  auto cost = [&](double dT) {
    double sum = 0.0;
    for (const auto& [T, Z] : reference) {
      if (T > t_max + 1e-12) break;
      const double rel = (front_at(track, T - dT) - Z) / Z;
      sum += std::isfinite(rel) ? rel * rel : 1e6;
    }
    return sum;
  };
  // A scan, not a local search: the cost of a sampled track has kinks, and the interval is short.
  const double step = 1e-4;
  ReleaseDelayFit fit;
  double best = std::numeric_limits<double>::infinity();
  for (double dT = lo; dT <= hi + 1e-12; dT += step)
    if (const double c = cost(dT); c < best) best = c, fit.delay = dT;
  fit.at_bound = fit.delay <= lo + step / 2 || fit.delay >= hi - step / 2;
  fit.errors = front_errors(track, reference, t_max, fit.delay);
  return fit;
}

}  // namespace usph::host
