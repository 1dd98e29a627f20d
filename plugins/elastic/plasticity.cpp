// Plasticity after Mueller, Keiser, Nealen, Pauly, Gross & Alexa 2004 (SCA, "Point based animation of elastic,
// plastic and melting objects", sec. 5.2), with the yield test on the deviatoric part (von Mises):
//   s = dev(eps_e) = eps_e - tr(eps_e)/D I;  if |s| > elastic_limit:  eps_p += f (1 - elastic_limit/|s|) s
//   if |eps_p| > plastic_limit:  eps_p *= plastic_limit/|eps_p|
// applied after each accepted step to the elastic strain of its start, f = min(1, creep dt); f = 1 is the radial return onto the yield surface (perfect plasticity), so a bar held past
// its limit keeps a permanent set eps_p = (1 - elastic_limit/|s|) s. Plastic flow is trace-free: it keeps volume.
#include <cmath>

#include "elastic.hpp"

namespace usph_elastic {

template <int D>
Mat<D> plastic_return(const Mat<D>& elastic_strain, const Mat<D>& plastic_strain, double limit, double cap,
                      double fraction) {
  const Mat<D> s = elastic_strain - elastic_strain.trace() / D * Mat<D>::Identity();
  const double norm = s.norm();
  Mat<D> out = plastic_strain;
  if (norm > limit) out += fraction * (1.0 - limit / norm) * s;
  if (const double p = out.norm(); p > cap) out *= cap / p;
  return out;
}

template Mat<2> plastic_return<2>(const Mat<2>&, const Mat<2>&, double, double, double);
template Mat<3> plastic_return<3>(const Mat<3>&, const Mat<3>&, double, double, double);

}  // namespace usph_elastic
