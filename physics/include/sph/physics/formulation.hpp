#pragma once
// A formulation: kernel x constitutive model x boundary treatment, chosen once per run from the
// scene (numerics.kernel, material.constitutive_model, numerics.boundary_treatment) and handed
// as one type to both engines' loops, the way HOOMD-blue hands an evaluator to its pair loop.
// The loops call only Form::kernel, Form::Model and Form::Boundary; adding a model or a
// treatment adds a header, an enumerator with its scene name (core/src/scene/scene_enums.cpp)
// and a case below, and both engines, the GPU-against-CPU test and the scene reader pick it up.
#include <cstdint>

#include "sph/physics/boundary/constitutive_points.hpp"
#include "sph/physics/constitutive/drucker_prager_model.hpp"
#include "sph/physics/kernels.hpp"

namespace sph {

/// numerics.boundary_treatment: what wall and body particles present to the soil.
enum class BoundaryTreatment : std::uint8_t {
  constitutive_points,  ///< boundary/constitutive_points.hpp (the paper's)
};

/// material.constitutive_model.
enum class ConstitutiveModel : std::uint8_t {
  drucker_prager,  ///< constitutive/drucker_prager_model.hpp
};

template <class KernelT, class ModelT, class BoundaryT>
struct Formulation {
  using Kernel = KernelT;
  using Model = ModelT;
  using Boundary = BoundaryT;
  Kernel kernel;
};

template <class F>
decltype(auto) with_boundary_treatment(BoundaryTreatment b, F&& f) {
  switch (b) {
    case BoundaryTreatment::constitutive_points:
    default: return f(ConstitutivePoints{});
  }
}

template <class F>
decltype(auto) with_constitutive_model(ConstitutiveModel m, F&& f) {
  switch (m) {
    case ConstitutiveModel::drucker_prager:
    default: return f(DruckerPragerModel{});
  }
}

/// Calls f(Formulation<...>{kernel}) for the run's kernel (smoothing length h), model and
/// boundary treatment.
template <class T, class F>
decltype(auto) with_formulation(KernelKind kernel, ConstitutiveModel model, BoundaryTreatment boundary, T h, F&& f) {
  return with_kernel(kernel, h, [&](auto k) -> decltype(auto) {
    return with_constitutive_model(model, [&](auto m) -> decltype(auto) {
      return with_boundary_treatment(boundary, [&](auto b) -> decltype(auto) {
        return f(Formulation<decltype(k), decltype(m), decltype(b)>{k});
      });
    });
  });
}

}  // namespace sph
