#include "wavestrike/sph/contact.hpp"

#include <cmath>
#include <stdexcept>

namespace wavestrike::sph {

ContactSettings parse_contact(const common::CaseNode& root, Real dp) {
  ContactSettings s;
  auto c = root.optional_map("contact");
  if (!c) return s;
  c->allow_keys({"stiffness", "exponent", "dp_avg", "gap", "design_pressure", "scaling", "pressure_floor", "pressure_filter"});
  s.enabled = true;
  if (c->has("gap") || c->has("design_pressure")) {
    if (c->has("stiffness")) c->fail("stiffness", "give 'stiffness' or 'gap' and 'design_pressure', not both");
    s.gap = c->real("gap", common::Bounds::positive());
    s.design_pressure = c->real("design_pressure", common::Bounds::positive());
  } else {
    s.stiffness = c->real("stiffness", common::Bounds::positive());
  }
  s.exponent = c->real_or("exponent", 4.0, common::Bounds::closed(1.0, 12.0));
  s.dp_avg = c->real_or("dp_avg", dp, common::Bounds::positive());
  s.scale_with_pressure = c->choice_or("scaling", "constant", {"constant", "pressure"}) == "pressure";
  if (s.scale_with_pressure && !s.stiffness_from_gap())
    c->fail("scaling", "'pressure' scales the K of gap and design_pressure: give those instead of stiffness");
  if ((c->has("pressure_floor") || c->has("pressure_filter")) && !s.scale_with_pressure)
    c->fail(c->has("pressure_floor") ? "pressure_floor" : "pressure_filter", "only with scaling: pressure");
  if (s.scale_with_pressure) {
    s.pressure_floor = c->real_or("pressure_floor", 0.1 * s.design_pressure, common::Bounds::positive());
    if (c->has("pressure_filter")) s.pressure_filter = c->real("pressure_filter", common::Bounds::positive());
  }
  return s;
}

namespace {
template <int D, class K>
Real wall_force_per_stiffness(const K& kernel, Real dp, Real d, const ContactSettings& s) {
  // Midpoint rule over the wall within the support; the integrand is smooth (the kernels are C2).
  const Real reach2 = kernel.support() * kernel.support() - d * d;
  if (reach2 <= 0) return 0;
  const Real reach = std::sqrt(reach2);
  const int steps = 4000;
  const Real drho = reach / steps;
  Real sum = 0;
  for (int k = 0; k < steps; ++k) {
    const Real rho = (k + 0.5) * drho;
    const Real r = std::sqrt(d * d + rho * rho);
    const Real along = -kernel.grad_factor(r) * d;  // |dW/dr| d / r
    const Real measure = D == 2 ? 2 * drho : 2 * M_PI * rho * drho;
    sum += std::pow(kernel.value(r), s.exponent - 1) * along * measure;
  }
  return std::pow(dp, D) * s.dp_avg * s.exponent / std::pow(kernel.value(s.dp_avg), s.exponent) * sum;
}
}  // namespace

Real contact_stiffness_for_gap(KernelType kernel, int dim, Real h, Real dp, const ContactSettings& s) {
  const Real d = s.gap * dp;
  const Real target = s.design_pressure * std::pow(dp, dim - 1);
  const Real per_k = dim == 2 ? with_kernel<2>(kernel, h, [&](const auto& k) { return wall_force_per_stiffness<2>(k, dp, d, s); })
                              : with_kernel<3>(kernel, h, [&](const auto& k) { return wall_force_per_stiffness<3>(k, dp, d, s); });
  if (!(per_k > 0)) throw std::invalid_argument("contact gap beyond the kernel support");
  return target / per_k;
}

ContactCapacity contact_layer_capacity(KernelType kernel, int dim, Real h, Real dp, const ContactSettings& s) {
  // F(d) is smooth with one peak: sample it over (0, 2h), then refine around the best sample (golden section).
  auto force = [&](Real d) {
    return dim == 2 ? with_kernel<2>(kernel, h, [&](const auto& k) { return wall_force_per_stiffness<2>(k, dp, d, s); })
                    : with_kernel<3>(kernel, h, [&](const auto& k) { return wall_force_per_stiffness<3>(k, dp, d, s); });
  };
  const int samples = 100;
  const Real reach = 2 * h;
  int best = 1;
  Real best_f = 0;
  for (int i = 1; i < samples; ++i) {
    const Real f = force(reach * i / samples);
    if (f > best_f) best_f = f, best = i;
  }
  Real a = reach * (best - 1) / samples, b = reach * (best + 1) / samples;
  const Real r = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 40; ++it) {
    const Real x1 = b - r * (b - a), x2 = a + r * (b - a);
    if (force(x1) > force(x2)) b = x2;
    else a = x1;
  }
  ContactCapacity c;
  c.peak_distance = 0.5 * (a + b);
  c.max_pressure = s.stiffness * force(c.peak_distance) / std::pow(dp, dim - 1);
  return c;
}

}  // namespace wavestrike::sph
