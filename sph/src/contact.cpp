#include "wavestrike/sph/contact.hpp"

namespace wavestrike::sph {

ContactSettings parse_contact(const common::CaseNode& root, Real dp) {
  ContactSettings s;
  auto c = root.optional_map("contact");
  if (!c) return s;
  c->allow_keys({"stiffness", "exponent", "dp_avg"});
  s.enabled = true;
  s.stiffness = c->real("stiffness", common::Bounds::positive());
  s.exponent = c->real_or("exponent", 4.0, common::Bounds::closed(1.0, 12.0));
  s.dp_avg = c->real_or("dp_avg", dp, common::Bounds::positive());
  return s;
}

}  // namespace wavestrike::sph
