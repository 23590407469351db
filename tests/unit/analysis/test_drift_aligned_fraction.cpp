// Fig. 1's drift-alone aligned fraction against its definition: the closed form equals GSL's
// quadrature of the speed integral and a 2D quadrature over the velocity's polar angle, and has
// the isotropic limit (1 - cos cone)/2 and the limit 1 for a drift far above the thermal speed.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "intrudermd/analysis/figures.hpp"

using namespace imd::analysis;

namespace {

struct P {
  double v, T, cone;
};

// In spherical coordinates about +x: the Gaussian's density at speed u and polar angle theta,
// integrated over theta < cone (inner) and u > 0 (outer), 2 pi u^2 sin(theta) N(u; v, T).
double density(double u, double th, const P& p) {
  const double ux = u * std::cos(th), up = u * std::sin(th);
  const double r2 = (ux - p.v) * (ux - p.v) + up * up;
  return 2.0 * std::numbers::pi * u * u * std::sin(th) * std::exp(-r2 / (2.0 * p.T)) /
         std::pow(2.0 * std::numbers::pi * p.T, 1.5);
}

double polar_quadrature(const P& p) {
  gsl_set_error_handler_off();
  gsl_integration_workspace* wi = gsl_integration_workspace_alloc(1000);
  gsl_integration_workspace* wo = gsl_integration_workspace_alloc(1000);
  struct Outer {
    const P* p;
    gsl_integration_workspace* wi;
  } o{&p, wi};
  gsl_function outer{[](double u, void* q) {
                       auto* o = static_cast<Outer*>(q);
                       struct In {
                         double u;
                         const P* p;
                       } in{u, o->p};
                       gsl_function f{[](double th, void* r) {
                                        auto* in = static_cast<In*>(r);
                                        return density(in->u, th, *in->p);
                                      },
                                      &in};
                       double res = 0, err = 0;
                       gsl_integration_qags(&f, 0.0, o->p->cone, 1e-13, 1e-11, 1000, o->wi, &res, &err);
                       return res;
                     },
                     &o};
  double res = 0, err = 0;
  const double hi = std::fabs(p.v) + 15.0 * std::sqrt(p.T);
  gsl_integration_qags(&outer, 0.0, hi, 1e-12, 1e-10, 1000, wo, &res, &err);
  gsl_integration_workspace_free(wi);
  gsl_integration_workspace_free(wo);
  return res;
}

}  // namespace

TEST(DriftAlignedFraction, ClosedFormEqualsTheQuadratureOfItsDefinition) {
  const double cone = 0.2 * std::numbers::pi;
  for (double v : {0.0, 0.3, 0.75, 1.7, -1.0, 4.0})
    for (double T : {1.0, 3.1}) {
      const double f = drift_aligned_fraction(v, T, cone);
      EXPECT_NEAR(f, polar_quadrature({v, T, cone}), 1e-9) << "v " << v << " T " << T;
    }
  // Isotropic: the solid-angle fraction of the cone, 9.55% at 0.2 pi.
  EXPECT_NEAR(drift_aligned_fraction(0.0, 2.0, cone), (1.0 - std::cos(cone)) / 2.0, 1e-14);
  EXPECT_NEAR(drift_aligned_fraction(0.0, 2.0, cone), 0.0954915, 1e-7);
  // A drift many thermal speeds along +x aligns everything; against it, nothing.
  EXPECT_NEAR(drift_aligned_fraction(60.0, 3.0, cone), 1.0, 1e-12);
  EXPECT_LT(drift_aligned_fraction(-20.0, 3.0, cone), 1e-12);
  EXPECT_THROW(drift_aligned_fraction(1.0, 0.0, cone), std::invalid_argument);
}
