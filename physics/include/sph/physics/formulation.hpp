#pragma once
// A formulation: kernel x constitutive model x boundary treatment, chosen once per run from the
// scene (numerics.kernel, material.constitutive_model, numerics.boundary_treatment) and handed
// as one type to both engines' loops, the way HOOMD-blue hands an evaluator to its pair loop.
// The loops call only Form::kernel, Form::Model and Form::Boundary; adding a model or a
// treatment adds a header, an enumerator with its scene name (core/src/scene/scene_enums.cpp)
// and a case below, and both engines, the GPU-against-CPU test and the scene reader pick it up.
#include <cstdint>

#include "sph/physics/boundary/adami.hpp"
#include "sph/physics/boundary/constitutive_points.hpp"
#include "sph/physics/boundary/dynamic_pressure.hpp"
#include "sph/physics/boundary/mirror.hpp"
#include "sph/physics/boundary/stress_update.hpp"
#include "sph/physics/constitutive/drucker_prager_model.hpp"
#include "sph/physics/kernels.hpp"

namespace sph {

/// numerics.boundary_treatment: what wall and body particles present to the soil.
enum class BoundaryTreatment : std::uint8_t {
  constitutive_points,  ///< boundary/constitutive_points.hpp (the paper's)
  adami,                ///< boundary/adami.hpp (extrapolated from the soil, no memory)
  mirror,               ///< boundary/mirror.hpp (the soil particle's own stress)
  dynamic_pressure,     ///< boundary/dynamic_pressure.hpp (DualSPHysics: pressure from density)
};

/// material.constitutive_model.
enum class ConstitutiveModel : std::uint8_t {
  drucker_prager,  ///< constitutive/drucker_prager_model.hpp
};

/// ArtificialStress: whether the run has the artificial stress (Eqs. 19-20) at all
/// (numerics.artificial_stress_epsilon > 0), fixed at compile time (issue 16 item 3): without it
/// pass A computes no R and pass B neither loads R nor computes F^n.
template <class KernelT, class ModelT, class BoundaryT, bool ArtificialStress = true>
struct Formulation {
  using Kernel = KernelT;
  using Model = ModelT;
  using Boundary = BoundaryT;
  static constexpr bool artificial_stress = ArtificialStress;
  Kernel kernel;
};

/// The terms a scene switches off, chosen once per run (issue 16 item 3). `specialise` false
/// keeps the general instantiation (every term compiled in, the zero ones computed as zero): the
/// reference a specialisation is measured and tested against.
struct FormulationTerms {
  bool artificial_stress = true;
  bool specialise = true;
};

template <class F>
decltype(auto) with_boundary_treatment(BoundaryTreatment b, F&& f) {
  switch (b) {
    case BoundaryTreatment::adami: return f(AdamiBoundary{});
    case BoundaryTreatment::mirror: return f(MirrorBoundary{});
    case BoundaryTreatment::dynamic_pressure: return f(DynamicPressureBoundary{});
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

/// Calls f(Formulation<...>{kernel}) for the run's kernel (smoothing length h), model,
/// boundary treatment and terms.
template <class T, class F>
void with_formulation(KernelKind kernel, ConstitutiveModel model, BoundaryTreatment boundary, FormulationTerms terms,
                      T h, F&& f) {
  with_kernel(kernel, h, [&](auto k) {
    with_constitutive_model(model, [&](auto m) {
      with_boundary_treatment(boundary, [&](auto b) {
        if (terms.artificial_stress || !terms.specialise)
          f(Formulation<decltype(k), decltype(m), decltype(b), true>{k});
        else
          f(Formulation<decltype(k), decltype(m), decltype(b), false>{k});
      });
    });
  });
}

}  // namespace sph
