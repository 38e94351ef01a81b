#include "analysis/rheology.hpp"

#include <algorithm>
#include <cmath>

namespace densus::analysis {

const std::vector<std::string>& rheology_constant_names() {
  static const std::vector<std::string> names = {"alpha", "phi_c", "b", "mu_c", "mu_F", "sqrt_K0"};
  return names;
}

double phi_of_K(const RheologyConstants& c, double K) { return c.phi_c - c.b * std::sqrt(K); }

double mu_of_K(const RheologyConstants& c, double K) {
  // sqrt(K0/K) written as sqrt_K0 / sqrt(K): the fit parameter is sqrt(K0) itself.
  return c.mu_c + (c.mu_F - c.mu_c) / (1.0 + c.sqrt_K0 / std::sqrt(K));
}

double mu_of_phi(double phi_c, double mu_c, double mu_F, double b_sqrt_K0, double phi) {
  const double distance = phi_c - phi;
  if (distance <= 0.0) return mu_c;
  // sqrt(K0 b^2/(phi_c - phi)^2) = sqrt(K0) b / (phi_c - phi); written as a ratio that stays
  // finite as phi -> phi_c.
  return mu_c + (mu_F - mu_c) * distance / (distance + b_sqrt_K0);
}

double mu_of_phi_smooth(double phi_c, double mu_c, double mu_F, double b_sqrt_K0, double phi) {
  const double distance = std::max(phi_c - phi, -0.5 * b_sqrt_K0);
  return mu_c + (mu_F - mu_c) * distance / (distance + b_sqrt_K0);
}

double mu_of_phi(const RheologyConstants& c, double phi) {
  return mu_of_phi(c.phi_c, c.mu_c, c.mu_F, c.b * c.sqrt_K0, phi);
}

double K_of_phi(const RheologyConstants& c, double phi) {
  const double distance = c.phi_c - phi;
  return distance > 0.0 ? (distance / c.b) * (distance / c.b) : 0.0;
}

}  // namespace densus::analysis
