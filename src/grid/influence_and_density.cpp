/// compute_influence_and_density (grid/fields.hpp): Ob and E from one forward
/// transform of the mask when both are FFTs of one precision, else each on its own.
#include <algorithm>
#include <vector>

#include "fields_detail.hpp"

namespace chargenav {

using namespace detail;

InfluenceAndDensity compute_influence_and_density(const GridMap& map, const ObstacleInfluenceOptions& ob_opt,
                                                  const DensityOptions& e_opt) {
  const ObSetup os = ob_setup(map, ob_opt);
  const DensitySetup ds = density_setup(map, e_opt);
  InfluenceAndDensity out;
  if (map.empty() || !os.truncated || ob_opt.outside_is_obstacle != e_opt.outside_is_obstacle ||
      (count_obstacles(map) == 0 && !os.outside)) {
    // Nothing to share (the literal untruncated Ob keeps its own, bit-identical path;
    // different outside rules transform different masks).
    out.influence = ObstacleInfluence::compute(map, ob_opt);
    out.density = ObstacleDensity::compute(map, e_opt);
    return out;
  }
  const FieldMethod ob_m = resolve_ob_method(map, os, ob_opt.method);
  const FieldMethod e_m = resolve_density_method(map, ds, e_opt.method);
  const bool outside = e_opt.outside_is_obstacle;
  const bool single_e = counts_fit_single(map, ds, mask_ones(map, outside));
  // Share the forward transform when both are FFTs of one precision: Ob
  // per_cell needs double; E needs double when its single-precision bound fails.
  const bool share = ob_m == FieldMethod::fft && e_m == FieldMethod::fft && (os.area ? single_e : true);
  if (!share) {
    out.influence = ObstacleInfluence::compute(map, ob_opt);
    out.density = ObstacleDensity::compute(map, e_opt);
    return out;
  }
  FieldsAccess::init(out.influence, map, ob_opt);
  FieldsAccess::init(out.density, map, e_opt, ds.scale);
  std::vector<double>& ob_values = FieldsAccess::values(out.influence);
  std::vector<std::uint32_t>& counts = FieldsAccess::counts(out.density);
  const detail::EvenKernel kob = ob_kernel(map, os);
  const detail::EvenKernel ke = disc_kernel(map, ds.lim_sq);
  const auto kind = outside ? detail::MaskKind::free_cells : detail::MaskKind::obstacles;
  const int rx = std::max(kob.ex, ke.ex);
  const int ry = std::max(kob.ey, ke.ey);
  double max_dev = 0.0;
  detail::assign_zeros(ob_values, map.padded_size());
  detail::assign_zeros(counts, map.padded_size());
  if (os.area) {
    detail::MaskSpectrum<float> spec(map, kind, rx, ry);
    spec.convolve(kob, false, ob_sink<float>(map, os, kind, ob_values.data()));
    spec.convolve(ke, true, density_sink<float>(map, ds, kind, counts.data(), max_dev));
  } else {
    detail::MaskSpectrum<double> spec(map, kind, rx, ry);
    spec.convolve(kob, false, ob_sink<double>(map, os, kind, ob_values.data()));
    spec.convolve(ke, true, density_sink<double>(map, ds, kind, counts.data(), max_dev));
  }
  if (max_dev > 0.25) out.density = ObstacleDensity::compute(map, e_opt);  // NB: never seen; exactness first
  return out;
}

}  // namespace chargenav
