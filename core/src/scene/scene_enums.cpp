// Scene-file names of the enumerations. The switches have no default so that a new
// enumerator without a name is a compiler warning.
#include "sph/scene/scene_enums.hpp"

namespace sph {

const char* to_string(DpMatching v) {
  switch (v) {
    case DpMatching::triaxial_compression: return "triaxial_compression";
    case DpMatching::triaxial_extension: return "triaxial_extension";
    case DpMatching::plane_strain: return "plane_strain";
  }
  return "?";
}

const char* to_string(KernelKind v) {
  switch (v) {
    case KernelKind::hyperbolic: return "hyperbolic";
    case KernelKind::cubic_spline: return "cubic_spline";
    case KernelKind::wendland_c2: return "wendland_c2";
  }
  return "?";
}

const char* to_string(ConstitutiveModel v) {
  switch (v) {
    case ConstitutiveModel::drucker_prager: return DruckerPragerModel::name;
  }
  return "?";
}

const char* to_string(BoundaryTreatment v) {
  switch (v) {
    case BoundaryTreatment::constitutive_points: return ConstitutivePoints::name;
    case BoundaryTreatment::adami: return AdamiBoundary::name;
    case BoundaryTreatment::mirror: return MirrorBoundary::name;
    case BoundaryTreatment::dynamic_pressure: return DynamicPressureBoundary::name;
  }
  return "?";
}

const char* to_string(IntegratorKind v) {
  switch (v) {
    case IntegratorKind::kick_drift_kick: return "kick_drift_kick";
  }
  return "?";
}

const char* to_string(NeighbourSearch v) {
  switch (v) {
    case NeighbourSearch::cell_list: return "cell_list";
    case NeighbourSearch::brute_force: return "brute_force";
  }
  return "?";
}

const char* to_string(K0Rule v) {
  switch (v) {
    case K0Rule::jaky: return "jaky";
    case K0Rule::elastic: return "elastic";
    case K0Rule::value: return "value";
  }
  return "?";
}

const char* to_string(BodyShape v) {
  switch (v) {
    case BodyShape::cylinder: return "cylinder";
    case BodyShape::hemisphere_nosed: return "hemisphere_nosed";
  }
  return "?";
}

const char* to_string(BodyMotion v) {
  switch (v) {
    case BodyMotion::vertical: return "vertical";
    case BodyMotion::free: return "free";
    case BodyMotion::fixed: return "fixed";
    case BodyMotion::prescribed: return "prescribed";
  }
  return "?";
}

const char* to_string(ViscositySoundSpeed v) {
  switch (v) {
    case ViscositySoundSpeed::p_wave: return "p_wave";
    case ViscositySoundSpeed::bar: return "bar";
  }
  return "?";
}

const char* to_string(InitialStress v) {
  switch (v) {
    case InitialStress::geostatic: return "geostatic";
    case InitialStress::zero: return "zero";
  }
  return "?";
}

const char* to_string(DomainSymmetry v) {
  switch (v) {
    case DomainSymmetry::none: return "none";
    case DomainSymmetry::half: return "half";
    case DomainSymmetry::quarter: return "quarter";
  }
  return "?";
}

template <>
const std::vector<DpMatching>& enum_values<DpMatching>() {
  static const std::vector<DpMatching> v{DpMatching::triaxial_compression, DpMatching::triaxial_extension,
                                         DpMatching::plane_strain};
  return v;
}
template <>
const std::vector<KernelKind>& enum_values<KernelKind>() {
  static const std::vector<KernelKind> v{KernelKind::hyperbolic, KernelKind::cubic_spline,
                                         KernelKind::wendland_c2};
  return v;
}
template <>
const std::vector<ConstitutiveModel>& enum_values<ConstitutiveModel>() {
  static const std::vector<ConstitutiveModel> v{ConstitutiveModel::drucker_prager};
  return v;
}
template <>
const std::vector<BoundaryTreatment>& enum_values<BoundaryTreatment>() {
  static const std::vector<BoundaryTreatment> v{BoundaryTreatment::constitutive_points, BoundaryTreatment::adami,
                                                 BoundaryTreatment::mirror, BoundaryTreatment::dynamic_pressure};
  return v;
}
template <>
const std::vector<IntegratorKind>& enum_values<IntegratorKind>() {
  static const std::vector<IntegratorKind> v{IntegratorKind::kick_drift_kick};
  return v;
}
template <>
const std::vector<NeighbourSearch>& enum_values<NeighbourSearch>() {
  static const std::vector<NeighbourSearch> v{NeighbourSearch::cell_list, NeighbourSearch::brute_force};
  return v;
}
template <>
const std::vector<K0Rule>& enum_values<K0Rule>() {
  static const std::vector<K0Rule> v{K0Rule::jaky, K0Rule::elastic, K0Rule::value};
  return v;
}
template <>
const std::vector<BodyShape>& enum_values<BodyShape>() {
  static const std::vector<BodyShape> v{BodyShape::cylinder, BodyShape::hemisphere_nosed};
  return v;
}
template <>
const std::vector<BodyMotion>& enum_values<BodyMotion>() {
  static const std::vector<BodyMotion> v{BodyMotion::vertical, BodyMotion::free, BodyMotion::fixed,
                                               BodyMotion::prescribed};
  return v;
}

template <>
const std::vector<DomainSymmetry>& enum_values<DomainSymmetry>() {
  static const std::vector<DomainSymmetry> v{DomainSymmetry::none, DomainSymmetry::half, DomainSymmetry::quarter};
  return v;
}

template <>
const std::vector<ViscositySoundSpeed>& enum_values<ViscositySoundSpeed>() {
  static const std::vector<ViscositySoundSpeed> v{ViscositySoundSpeed::p_wave, ViscositySoundSpeed::bar};
  return v;
}
template <>
const std::vector<InitialStress>& enum_values<InitialStress>() {
  static const std::vector<InitialStress> v{InitialStress::geostatic, InitialStress::zero};
  return v;
}

}  // namespace sph
