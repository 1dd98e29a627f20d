// The dam-break front against Martin & Moyce (1952) with a release delay: the experiment's column started to move
// some time after its clock (the diaphragm took time to clear), which the model does not contain. The comparison
// takes the run at T - dT against the experiment at T, with one dT fitted by least squares over the experiment's
// points (relative errors), bounded to [0, 0.3]; a fit at a bound is reported as such, never hidden.
//
// Thread-safety: pure functions.
#pragma once

#include <utility>
#include <vector>

namespace usph::host {

using FrontTrack = std::vector<std::pair<double, double>>;  // (T, Z) samples, T increasing

// Z of the track at T, linear between samples; NaN outside the track.
double front_at(const FrontTrack& track, double T);

struct FrontErrors {
  double mean = 0.0, worst = 0.0;  // relative |Z_run(T - dT) - Z| / Z over the points
  int points = 0;
};
// The errors with the run shifted by dT, over the reference points with T <= t_max.
FrontErrors front_errors(const FrontTrack& track, const FrontTrack& reference, double t_max, double dT);

struct ReleaseDelayFit {
  double delay = 0.0;     // dT
  bool at_bound = false;  // the optimum lies at (or beyond) a bound of [lo, hi]
  FrontErrors errors;     // with dT applied
};
// The dT in [lo, hi] that minimises the sum of squared relative errors (a scan in steps of 1e-4 of T).
ReleaseDelayFit fit_release_delay(const FrontTrack& track, const FrontTrack& reference, double t_max, double lo = 0.0,
                                  double hi = 0.3);

}  // namespace usph::host
