#pragma once
// Names of the scene enumerations as written in scene files (data/scenes/README.md), and
// the reverse look-up. to_string() itself is declared in scene.hpp.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sph/scene/scene.hpp"

namespace sph {

/// Every value of an enumeration, in declaration order (for look-ups, messages and docs).
template <class E>
const std::vector<E>& enum_values();
template <> const std::vector<DpMatching>& enum_values<DpMatching>();
template <> const std::vector<KernelKind>& enum_values<KernelKind>();
template <> const std::vector<ConstitutiveModel>& enum_values<ConstitutiveModel>();
template <> const std::vector<BoundaryTreatment>& enum_values<BoundaryTreatment>();
template <> const std::vector<IntegratorKind>& enum_values<IntegratorKind>();
template <> const std::vector<NeighbourSearch>& enum_values<NeighbourSearch>();
template <> const std::vector<K0Rule>& enum_values<K0Rule>();
template <> const std::vector<BodyShape>& enum_values<BodyShape>();
template <> const std::vector<BodyMotion>& enum_values<BodyMotion>();
template <> const std::vector<DomainSymmetry>& enum_values<DomainSymmetry>();
template <> const std::vector<ViscositySoundSpeed>& enum_values<ViscositySoundSpeed>();
template <> const std::vector<InitialStress>& enum_values<InitialStress>();

/// The value named `text` exactly (case-sensitive), or nullopt.
template <class E>
std::optional<E> from_string(std::string_view text) {
  for (E e : enum_values<E>())
    if (text == to_string(e)) return e;
  return std::nullopt;
}

/// The allowed names joined by `separator`, e.g. "hyperbolic | cubic_spline | wendland_c2".
template <class E>
std::string enum_names(std::string_view separator = " | ") {
  std::string out;
  for (E e : enum_values<E>()) {
    if (!out.empty()) out += separator;
    out += to_string(e);
  }
  return out;
}

}  // namespace sph
