#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

#include <algorithm>

// φ from γ and β in either form (docs/design.md §3): Rimon–Koditschek φ = γ/(γ^κ + β)^(1/κ)
// (default, φ ∈ [0, 1)) or the paper's printed φ = γ^(κ+1)/(γ^κ + β)^(1/κ); the chain rule
// to ∇_z φ and ∂φ/∂t from ∇γ, ∇β and their time derivatives; and the reshaping
// V = −ln(1 − φ) of the R–K form, which keeps the critical points and makes V a barrier
// (docs/navigation.md §2). S = γ^κ + β > 0 is checked by the caller.
namespace surfctl {

void NavigationFunction::navigationValue(Workspace& ws, double gamma, double beta, double gk, double S, double dgamma_dt,
                                         double dbeta_dt) {
  NavigationEvaluation& e = ws.eval;
  const double kappa = params_.kappa;
  const double S_inv_k = std::pow(S, -1.0 / kappa);
  const double S_inv_k1 = S_inv_k / S;
  double phi, phi_g, phi_b;
  if (params_.form == NavigationForm::RimonKoditschek) {
    phi = gamma * S_inv_k;
    phi_g = beta * S_inv_k1;
    phi_b = -(gamma / kappa) * S_inv_k1;
  } else {
    const double gk1 = gk * gamma;
    phi = gk1 * S_inv_k;
    phi_g = gk * S_inv_k1 * ((kappa + 1.0) * S - gk);
    phi_b = -(gk1 / kappa) * S_inv_k1;
  }
  e.phi = phi;
  e.grad = phi_g * grad_gamma_ + phi_b * grad_beta_;
  e.dV_dt = phi_g * dgamma_dt + phi_b * dbeta_dt;
  e.V = phi;
  if (params_.log_reshape && params_.form == NavigationForm::RimonKoditschek) {
    // V = −ln(1 − φ); 1 − φ > 0 inside the valid set. The floor only matters within
    // rounding of the boundary, where it keeps V and ∇V finite.
    const double one_minus = std::max(1.0 - phi, 1e-15);
    e.V = -std::log(one_minus);
    e.grad /= one_minus;
    e.dV_dt /= one_minus;
  }
  e.value_finite = std::isfinite(e.V) && e.grad.allFinite() && std::isfinite(e.dV_dt);
  if (!e.value_finite) {
    e.valid = false;
    e.violated = NavigationFactor::Denominator;
    e.grad.setZero();
    e.dV_dt = 0.0;
  }
}

}  // namespace surfctl
